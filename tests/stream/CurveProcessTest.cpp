// CURVE on the real processes over real loopback sockets (CURVE works on 127.0.0.1 as anywhere):
// `aspace keygen` key files; a capture that is a CURVE server with an allow-list sends to the
// listener holding an allowed key and nothing to one with another key, with no key, or with the
// wrong server key, and counts and logs each refusal; off-loopback binds are refused without CURVE.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "ChildProcess.h"
#include "StatsLine.h"
#include "aspace/base/FileError.h"
#include "aspace/stream/CurveKeys.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::stream::CurveKeys;
using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;

namespace {
const std::string kBinary = ASPACE_BINARY;
const std::string kWalk1 = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";

/// A fresh directory with keys server, client and other (aspace keygen) and an allow-list of client.
std::string keyDirectory(const std::string& name) {
  const std::string dir = std::string(::testing::TempDir()) + "aspace_curve_" + std::to_string(::getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* who : {"server", "client", "other"}) {
    ChildProcess keygen("keygen", {kBinary, "keygen", dir + "/" + who});
    EXPECT_EQ(keygen.wait(10000), 0) << keygen.err();
  }
  std::filesystem::copy_file(dir + "/client.pub", dir + "/allow");
  return dir;
}

json listenStats(const ChildProcess& listener) { return aspace::test::lastStatsLine(listener); }
}  // namespace

TEST(Curve, KeygenWritesASecretFileOnlyItsOwnerMayReadAndNeverOverwrites) {
  const std::string dir = keyDirectory("keygen");
  struct stat st {};
  ASSERT_EQ(::stat((dir + "/server.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(::stat((dir + "/server.pub").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  const auto pair = CurveKeys::readSecret(dir + "/server.key");
  EXPECT_TRUE(CurveKeys::isKey(pair.public_key));
  EXPECT_EQ(CurveKeys::publicOf(pair.secret_key), pair.public_key);
  EXPECT_EQ(CurveKeys::readPublic(dir + "/server.pub"), pair.public_key);
  EXPECT_EQ(CurveKeys::readPublic(pair.public_key), pair.public_key);  // the key itself
  EXPECT_EQ(CurveKeys::readAllowList(dir + "/allow"), std::vector<std::string>{CurveKeys::readPublic(dir + "/client.pub")});

  ChildProcess again("keygen", {kBinary, "keygen", dir + "/server"});
  EXPECT_EQ(again.wait(10000), 1);
  EXPECT_NE(again.err().find("error: " + dir + "/server.key: cannot create: File exists"), std::string::npos) << again.err();
  EXPECT_EQ(CurveKeys::readSecret(dir + "/server.key").secret_key, pair.secret_key);  // untouched

  // A secret others may read, an allow-list holding a secret, a bad key: refused, naming the file.
  ::chmod((dir + "/other.key").c_str(), 0644);
  ChildProcess loose("capture", {kBinary, "capture", kWalk1, "--publish", std::to_string(freePortPair()), "--max",
                                 "--curve-secret", dir + "/other.key"});
  EXPECT_EQ(loose.wait(10000), 1);
  EXPECT_NE(loose.err().find("error: " + dir + "/other.key: secret key file may be read by others (mode 644)"),
            std::string::npos) << loose.err();
  EXPECT_THROW(CurveKeys::readAllowList(dir + "/server.key"), aspace::base::FileError);
  { std::ofstream(dir + "/bad") << "public-key = not-a-key\n"; }
  try {
    CurveKeys::readAllowList(dir + "/bad");
    ADD_FAILURE() << "a bad key was read";
  } catch (const aspace::base::FileError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/bad: line 1: expected a 40-character Z85 CURVE key"), std::string::npos);
  }
}

TEST(Curve, OnlyTheAllowedKeyReceivesAndEveryRefusalIsCountedAndLoggedOnce) {
  const std::string dir = keyDirectory("allow");
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, "--publish", ep, "--loop", "--curve-secret",
                                   dir + "/server.key", "--curve-allow", dir + "/allow"});
  ASSERT_TRUE(capture.waitForErr("capture: publishing", 10000)) << capture.err();
  auto listen = [&](const std::string& name, std::vector<std::string> keys) {
    std::vector<std::string> argv{kBinary, "listen", ep, "--json", "--count", "10", "--timeout", "3"};
    argv.insert(argv.end(), keys.begin(), keys.end());
    return std::make_unique<ChildProcess>(name, argv);
  };
  // All at once: the right key, another key, no key, the right key against another server's key,
  // and a key made for the socket (encrypted, but not on the list).
  auto right = listen("right", {"--curve-server", dir + "/server.pub", "--curve-secret", dir + "/client.key"});
  auto other = listen("other", {"--curve-server", dir + "/server.pub", "--curve-secret", dir + "/other.key"});
  auto none = listen("none", {});
  auto wrong_server = listen("wrong-server", {"--curve-server", dir + "/other.pub", "--curve-secret", dir + "/client.key"});
  auto ephemeral = listen("ephemeral", {"--curve-server", dir + "/server.pub"});
  ASSERT_EQ(right->wait(15000), 0) << right->err();
  const auto got = lines(right->out());
  ASSERT_EQ(got.size(), 10u);
  EXPECT_EQ(json::parse(got[0])["session"], "subject01_walk1");
  EXPECT_EQ(listenStats(*right)["snapshot"], "ok");  // the state endpoint is a CURVE server too
  for (auto* refused : {other.get(), none.get(), wrong_server.get(), ephemeral.get()}) {
    EXPECT_EQ(refused->wait(15000), 3) << refused->err();  // --count not reached
    EXPECT_EQ(refused->out(), "");
    EXPECT_EQ(listenStats(*refused)["decoded"], 0);
    EXPECT_EQ(listenStats(*refused)["snapshot"], "timeout");
  }
  capture.signal(SIGTERM);
  ASSERT_EQ(capture.wait(5000), 0);
  const std::string err = capture.err();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(handshakes refused (\d+) \(curve: (\d+) admitted, (\d+) refused by the allow-list\))")))
      << err;
  const int handshakes_refused = std::stoi(m[1]), admitted = std::stoi(m[2]), refused = std::stoi(m[3]);
  EXPECT_GE(admitted, 2);  // the subscriber and its snapshot request
  EXPECT_GE(refused, 2);   // other and ephemeral, each reconnecting every 100 ms for 3 s
  EXPECT_GE(handshakes_refused, 4);  // none and wrong-server too, on the publisher
  // Once per peer: the refused key once, however many attempts.
  const std::string other_key = CurveKeys::readPublic(dir + "/other.pub");
  const std::string line = "curve: refused client key " + other_key + " from 127.0.0.1";
  const auto first = err.find(line);
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find(line, first + 1), std::string::npos) << err;
  EXPECT_EQ(err.find("curve: refused client key " + CurveKeys::readPublic(dir + "/client.pub")), std::string::npos);
  EXPECT_NE(err.find("publisher: refused peer 127.0.0.1 on port " + std::to_string(port) + ": its handshake failed"),
            std::string::npos) << err;
}

TEST(Curve, BindingOffLoopbackNeedsCurveWithAnAllowListOrInsecure) {
  const std::string dir = keyDirectory("bind");
  const std::string ep = "tcp://0.0.0.0:" + std::to_string(freePortPair());
  ChildProcess plain("plain", {kBinary, "capture", kWalk1, "--publish", ep, "--max"});
  EXPECT_EQ(plain.wait(10000), 1);
  EXPECT_NE(plain.err().find("error: refusing to bind " + ep + " off loopback without CURVE"), std::string::npos) << plain.err();
  ChildProcess open_list("no-allow", {kBinary, "capture", kWalk1, "--publish", ep, "--max", "--curve-secret", dir + "/server.key"});
  EXPECT_EQ(open_list.wait(10000), 1);
  EXPECT_NE(open_list.err().find("off loopback with CURVE but no --curve-allow"), std::string::npos) << open_list.err();
  // Guarded, or said to be insecure: it binds (and a loopback listener with the key receives).
  ChildProcess guarded("guarded", {kBinary, "capture", kWalk1, "--publish", ep, "--loop", "--curve-secret",
                                   dir + "/server.key", "--curve-allow", dir + "/allow"});
  ASSERT_TRUE(guarded.waitForErr("capture: publishing", 10000)) << guarded.err();
  ChildProcess listener("listen", {kBinary, "listen", "tcp://127.0.0.1:" + ep.substr(ep.rfind(':') + 1), "--count", "3",
                                   "--timeout", "10", "--curve-server", dir + "/server.pub", "--curve-secret",
                                   dir + "/client.key"});
  EXPECT_EQ(listener.wait(15000), 0) << listener.err();
  guarded.signal(SIGTERM);
  EXPECT_EQ(guarded.wait(5000), 0);
  ChildProcess insecure("insecure", {kBinary, "capture", kWalk1, "--publish", ep, "--max", "--insecure", "--quiet"});
  EXPECT_EQ(insecure.wait(10000), 0) << insecure.err();
}

}  // namespace ASPACE_TEST_FILE
