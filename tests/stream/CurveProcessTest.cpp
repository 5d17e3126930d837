// CURVE on the real processes over real loopback sockets (CURVE works on 127.0.0.1 as anywhere):
// `aspace keygen` key files; a capture that is a CURVE server with an allow-list sends to the
// listener holding an allowed key and nothing to one with another key, with no key, or with the
// wrong server key, and counts and logs each refusal; off-loopback binds are refused without CURVE.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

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

namespace {
/// The FileError message a call throws ("" when it throws none or another kind).
template <class F>
std::string refusal(F&& call) {
  try {
    call();
  } catch (const aspace::base::FileError& e) {
    return e.what();
  } catch (...) {
    return "another exception";
  }
  return "";
}

void writeFile(const std::string& path, const std::string& bytes, mode_t mode = 0600) {
  { std::ofstream(path, std::ios::binary) << bytes; }
  ::chmod(path.c_str(), mode);
}
}  // namespace

TEST(Curve, KeyFilesThatAreEmptyNotRegularTooLongOrBinaryAreRefusedNamingTheFile) {
  const std::string dir = keyDirectory("bad-input");
  const std::string empty = dir + "/empty", fifo = dir + "/fifo", big = dir + "/big", huge = dir + "/huge",
                    long_line = dir + "/long-line", binary = dir + "/binary", comments = dir + "/comments";
  writeFile(empty, "");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);  // no writer: an open for reading would block without O_NONBLOCK
  std::string comment_lines;  // over the 16 KiB of a key file, under an allow-list's 1 MiB
  for (int k = 0; k < 400; ++k) comment_lines += std::string(49, '#') + "\n";
  writeFile(big, comment_lines + "\n");
  writeFile(huge, std::string((1 << 20) + 1, '\n'));
  writeFile(long_line, "public-key = " + std::string(2000, 'x') + "\n");
  writeFile(binary, std::string("\x7f" "ELF\x02\x01\x01\x00", 8) + std::string(64, '\0'));
  writeFile(comments, "# nothing but a comment\n");
  // Each reader, each input: "FILE: reason".
  struct Case {
    std::string path, reason;
  };
  const std::vector<Case> every_reader = {
      {empty, "empty file, expected a CURVE"},
      {fifo, "is a FIFO (named pipe), expected a regular file"},
      {"/dev/zero", "is a character device, expected a regular file"},
      {dir, "is a directory, expected a regular file"},
      {huge, "1048577 bytes, more than the"},
      {long_line, "line 1: 2013 characters, longer than a key line can be (1024)"},
      {binary, "not a text file: byte 0x7f at offset 0"},
  };
  for (const auto& c : every_reader) {
    const std::string prefix = c.path + ": ";
    for (const std::string& got : {refusal([&] { CurveKeys::readSecret(c.path); }),
                                   refusal([&] { CurveKeys::readPublic(c.path); }),
                                   refusal([&] { CurveKeys::readAllowList(c.path); })}) {
      EXPECT_EQ(got.rfind(prefix, 0), 0u) << c.path << ": " << got;
      EXPECT_NE(got.find(c.reason), std::string::npos) << c.path << ": " << got;
    }
  }
  // A key file is bounded at 16 KiB, an allow-list at 1 MiB (20 000 bytes of comments is none).
  EXPECT_NE(refusal([&] { CurveKeys::readSecret(big); }).find(big + ": 20001 bytes, more than the 16384-byte limit for a CURVE key file"),
            std::string::npos);
  EXPECT_NE(refusal([&] { CurveKeys::readPublic(big); }).find("16384-byte limit for a CURVE public key file"), std::string::npos);
  EXPECT_EQ(refusal([&] { CurveKeys::readAllowList(big); }), big + ": no public keys (one a line, bare or as 'public-key = KEY')");
  EXPECT_EQ(refusal([&] { CurveKeys::readSecret(comments); }), comments + ": no 'secret-key = KEY' line (is it a .pub file?)");
  // A control byte past the start is named where it is.
  writeFile(binary, "public-key = abc\x01\n");
  EXPECT_EQ(refusal([&] { CurveKeys::readAllowList(binary); }),
            binary + ": not a text file: byte 0x01 at offset 16 (expected a CURVE allow-list)");

  // Through the commands: `error: FILE: reason`, exit status 1, at once (the FIFO does not hang).
  const std::string port = std::to_string(freePortPair());
  const std::vector<std::pair<std::vector<std::string>, std::string>> commands = {
      {{"capture", kWalk1, "--publish", port, "--max", "--curve-secret", dir + "/server.key", "--curve-allow", fifo},
       "error: " + fifo + ": is a FIFO (named pipe), expected a regular file"},
      {{"listen", port, "--count", "1", "--timeout", "1", "--curve-server", "/dev/zero"},
       "error: /dev/zero: is a character device, expected a regular file"},
      {{"listen", port, "--count", "1", "--timeout", "1", "--curve-server", dir + "/server.pub", "--curve-secret", empty},
       "error: " + empty + ": empty file, expected a CURVE key file"},
      {{"proxy", "--from", port, "--publish", std::to_string(freePortPair()), "--curve-secret", binary},
       "error: " + binary + ": not a text file: byte 0x01 at offset 16"},
  };
  for (const auto& [args, message] : commands) {
    std::vector<std::string> argv{kBinary};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess command(args[0], argv);
    EXPECT_EQ(command.wait(10000), 1) << command.err();
    EXPECT_NE(command.err().find(message), std::string::npos) << command.err();
  }
}

TEST(Curve, ThroughAProxyOnlyTheAllowedKeyReceivesEndToEnd) {
  // capture (CURVE server, admits the proxy) -> proxy (CURVE client upstream, CURVE server
  // downstream admitting the client) -> listeners with the client's key and with another key.
  const std::string dir = keyDirectory("proxy");
  for (const char* who : {"capture", "proxy"}) {
    ChildProcess keygen("keygen", {kBinary, "keygen", dir + "/" + who});
    ASSERT_EQ(keygen.wait(10000), 0) << keygen.err();
  }
  const std::string capture_ep = "tcp://127.0.0.1:" + std::to_string(freePortPair());
  const std::string proxy_ep = "tcp://127.0.0.1:" + std::to_string(freePortPair());
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, "--publish", capture_ep, "--loop", "--curve-secret",
                                   dir + "/capture.key", "--curve-allow", dir + "/proxy.pub"});
  ASSERT_TRUE(capture.waitForErr("capture: publishing", 10000)) << capture.err();
  ChildProcess proxy("proxy", {kBinary, "proxy", "--from", capture_ep, "--publish", proxy_ep, "--curve-secret",
                               dir + "/proxy.key", "--curve-server", dir + "/capture.pub", "--curve-allow", dir + "/allow"});
  ASSERT_TRUE(proxy.waitForErr("proxy: from", 10000)) << proxy.err();
  auto listen = [&](const std::string& name, const std::string& key) {
    return std::make_unique<ChildProcess>(
        name, std::vector<std::string>{kBinary, "listen", proxy_ep, "--json", "--count", "10", "--timeout", "3",
                                       "--curve-server", dir + "/proxy.pub", "--curve-secret", key});
  };
  auto right = listen("right", dir + "/client.key");
  auto other = listen("other", dir + "/other.key");
  ASSERT_EQ(right->wait(15000), 0) << right->err();
  const auto got = lines(right->out());
  ASSERT_EQ(got.size(), 10u);
  EXPECT_EQ(json::parse(got[0])["session"], "subject01_walk1");
  EXPECT_EQ(listenStats(*right)["snapshot"], "ok");  // the proxy's state endpoint, from the capture's (over CURVE)
  EXPECT_GE(listenStats(*right)["snapshot_entries"], 1);
  EXPECT_EQ(other->wait(15000), 3) << other->err();  // --count not reached
  EXPECT_EQ(other->out(), "");
  EXPECT_EQ(listenStats(*other)["decoded"], 0);
  EXPECT_EQ(listenStats(*other)["snapshot"], "timeout");

  ASSERT_TRUE(proxy.waitForHandler(SIGTERM, 5000));
  proxy.signal(SIGTERM);
  ASSERT_EQ(proxy.wait(5000), 0) << proxy.err();
  const auto proxy_line = lines(proxy.err()).back();
  const json stats = json::parse(proxy_line.substr(proxy_line.find('{')));
  EXPECT_EQ(stats["snapshot_failures"], 0);  // its own fetch from the capture passed the capture's ZAP
  EXPECT_GE(stats["snapshot_entries"], 1);
  EXPECT_GT(stats["received"], 0);
  EXPECT_GE(stats["curve_admitted"], 2);  // the client's subscriber and its snapshot request
  EXPECT_GE(stats["curve_refused"], 2);   // the other key's, on both endpoints, retried
  EXPECT_NE(proxy.err().find("curve: refused client key " + CurveKeys::readPublic(dir + "/other.pub")), std::string::npos)
      << proxy.err();
  capture.signal(SIGTERM);
  ASSERT_EQ(capture.wait(5000), 0);
  std::smatch m;
  const std::string err = capture.err();
  ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(\(curve: (\d+) admitted, (\d+) refused by the allow-list\))"))) << err;
  EXPECT_GE(std::stoi(m[1]), 2);  // the proxy's subscriber and its snapshot request
  EXPECT_EQ(std::stoi(m[2]), 0);
}

TEST(Curve, AProxyReadsPublishersWithKeysOfTheirOwn) {
  // Two captures with different key pairs, each admitting the proxy; the proxy names each one's
  // key with --curve-server ENDPOINT=KEY (the state endpoint beside it, port + 1, takes it too).
  const std::string dir = keyDirectory("per-endpoint");
  for (const char* who : {"capture1", "capture2", "proxy"}) {
    ChildProcess keygen("keygen", {kBinary, "keygen", dir + "/" + who});
    ASSERT_EQ(keygen.wait(10000), 0) << keygen.err();
  }
  const std::string a = "tcp://127.0.0.1:" + std::to_string(freePortPair());
  const std::string b = "tcp://127.0.0.1:" + std::to_string(freePortPair());
  const std::string proxy_ep = "tcp://127.0.0.1:" + std::to_string(freePortPair());
  ChildProcess capture1("capture1", {kBinary, "capture", kWalk1, "--session", "one", "--publish", a, "--loop", "--curve-secret",
                                     dir + "/capture1.key", "--curve-allow", dir + "/proxy.pub"});
  ChildProcess capture2("capture2", {kBinary, "capture", kWalk1, "--session", "two", "--publish", b, "--loop", "--curve-secret",
                                     dir + "/capture2.key", "--curve-allow", dir + "/proxy.pub"});
  ASSERT_TRUE(capture1.waitForErr("capture: publishing", 10000)) << capture1.err();
  ASSERT_TRUE(capture2.waitForErr("capture: publishing", 10000)) << capture2.err();
  // A key for one of them only: refused at start, naming the other (never a plain connection beside).
  ChildProcess missing("missing", {kBinary, "proxy", "--from", a, b, "--publish", proxy_ep, "--curve-secret",
                                   dir + "/proxy.key", "--curve-server", a + "=" + dir + "/capture1.pub"});
  EXPECT_EQ(missing.wait(10000), 1);
  EXPECT_NE(missing.err().find("error: no CURVE server key for " + b), std::string::npos) << missing.err();
  ChildProcess proxy("proxy", {kBinary, "proxy", "--from", a, b, "--publish", proxy_ep, "--curve-secret",
                               dir + "/proxy.key", "--curve-server", a + "=" + dir + "/capture1.pub", "--curve-server",
                               b + "=" + dir + "/capture2.pub", "--curve-allow", dir + "/allow"});
  ASSERT_TRUE(proxy.waitForErr("proxy: from", 10000)) << proxy.err();
  ChildProcess listener("listen", {kBinary, "listen", proxy_ep, "--json", "--count", "60", "--timeout", "5",
                                   "--curve-server", dir + "/proxy.pub", "--curve-secret", dir + "/client.key"});
  ASSERT_EQ(listener.wait(15000), 0) << listener.err();
  std::set<std::string> sessions;
  for (const auto& line : lines(listener.out())) sessions.insert(json::parse(line)["session"].get<std::string>());
  EXPECT_EQ(sessions, (std::set<std::string>{"one", "two"}));
  ASSERT_TRUE(proxy.waitForHandler(SIGTERM, 5000));
  proxy.signal(SIGTERM);
  ASSERT_EQ(proxy.wait(5000), 0) << proxy.err();
  const auto proxy_line = lines(proxy.err()).back();
  const json stats = json::parse(proxy_line.substr(proxy_line.find('{')));
  EXPECT_GE(stats["snapshot_fetches"], 2);
  EXPECT_EQ(stats["snapshot_failures"], 0);  // each state endpoint took its publisher's key
  for (auto* capture : {&capture1, &capture2}) {
    capture->signal(SIGTERM);
    ASSERT_EQ(capture->wait(5000), 0);
    std::smatch m;
    const std::string err = capture->err();
    ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(\(curve: (\d+) admitted, (\d+) refused)"))) << err;
    EXPECT_GE(std::stoi(m[1]), 2);  // the proxy's subscriber and its snapshot request
  }
}

}  // namespace ASPACE_TEST_FILE
