// Signals and exit status (docs/hardening.md, README "Exit status"): SIGHUP stops every long-running
// command as SIGTERM does (a recording closed cleanly); `aspace demo` takes its children with it
// when it is killed (SIGKILL included); exit status 0 ok, 1 runtime error, 2 usage error; ports
// outside 1-65535 refused; an unknown command named.
#include <gtest/gtest.h>

#include <dirent.h>

#include <nlohmann/json.hpp>

#include "Campaign.h"
#include "stream/OnlineFixture.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using namespace aspace::harden;

namespace {
const std::string kBinary = ASPACE_BINARY;
std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }

/// Children of `parent` now (from /proc).
std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  DIR* proc = ::opendir("/proc");
  while (dirent* e = proc ? ::readdir(proc) : nullptr) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') out.push_back(pid);
  }
  if (proc) ::closedir(proc);
  return out;
}
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
}
}  // namespace

TEST(Signals, SighupStopsEveryLongRunningCommandCleanly) {
  // Before: SIGHUP killed every command, leaving a recording unclosed.
  Scratch dir("sighup");
  const int cap = freePortPair(), onl = freePortPair(), rep = freePortPair();
  const std::string walk = aspace::test::kCmu + "35_01.amc";
  ChildProcess capture("capture", {kBinary, "capture", walk, "--publish", ep(cap), "--loop"});
  ChildProcess record("record", {kBinary, "record", "--from", ep(cap), "--out", dir.file("hup.asr")});
  ChildProcess listen("listen", {kBinary, "listen", ep(cap), "--json"});
  ChildProcess online("online", {kBinary, "online", "--model", aspace::test::subject07Model(), "--frames", ep(cap),
                                 "--publish", ep(onl)});
  ASSERT_TRUE(capture.waitForErr("publishing", 5000));
  ASSERT_TRUE(online.waitForErr("publishing on", 15000)) << online.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  for (ChildProcess* p : {&record, &listen, &online, &capture}) {
    p->signal(SIGHUP);
    EXPECT_EQ(p->wait(2000), 0) << p->err();
  }
  const CommandRun info = run({"sessions", "info", dir.file("hup.asr")});
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("closed cleanly"), std::string::npos) << info.out;
  ChildProcess replay("replay", {kBinary, "replay", dir.file("hup.asr"), "--publish", ep(rep)});
  ASSERT_TRUE(replay.waitForErr("session(s)", 5000)) << replay.err();
  replay.signal(SIGHUP);
  EXPECT_EQ(replay.wait(2000), 0) << replay.err();
}

TEST(Signals, DemoTakesItsChildrenWithItWhenKilled) {
  // Before: a SIGKILLed demo left its `capture --loop` and `online` children running.
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  ChildProcess demo("demo", {kBinary, "demo", "--model", model, "--no-report", "--seconds", "60"});
  std::vector<pid_t> children;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (children.size() < 2 && std::chrono::steady_clock::now() < until) {
    children = childrenOf(demo.pid());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(children.size(), 2u) << demo.out() << demo.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  demo.signal(SIGKILL);
  demo.wait(2000);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  bool any = true;
  while (any && std::chrono::steady_clock::now() < deadline) {
    any = false;
    for (pid_t c : children) any |= alive(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_FALSE(any) << "children still running after the demo was killed";
  for (pid_t c : children)
    if (alive(c)) ::kill(c, SIGKILL);  // leave nothing behind either way
}

TEST(ExitStatus, UsageErrorsAreTwoRuntimeErrorsOne) {
  const std::string walk = data("trc/opensim/subject01_walk1.trc");
  struct Case {
    std::vector<std::string> args;
    int status;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"frobnicate"}, 2, "error: unknown command 'frobnicate'; expected one of "},
      {{}, 2, "error: no command given"},
      {{"capture", walk, "--publish", "99999"}, 2, "port 99999 is outside 1-65535"},  // was bound as 34463
      {{"capture", walk, "--publish", "0"}, 2, "port 0 is outside 1-65535"},
      {{"capture", walk, "--publish", "tcp://127.0.0.1:70000"}, 2, "port 70000 is outside 1-65535"},
      {{"online", "--model", "m", "--frames", "5555", "--publish", "65536"}, 2, "port 65536 is outside 1-65535"},
      {{"monitor", "--from", "99999"}, 2, "port 99999 is outside 1-65535"},
      {{"monitor", "--from", "5555", "--http", "127.0.0.1:70000"}, 2, "the port is out of range"},
      {{"demo", "--http", "localhost:x"}, 2, "the port is not a number"},
      {{"capture", walk}, 2, "--publish is required"},  // CLI11 said 106
      {{"capture", walk, "--publish", "5555", "--rate", "fast"}, 2, "--rate"},
      {{"capture", walk, "--publish", "5555", "--no-such-flag"}, 2, "--no-such-flag"},
      {{"capture", "--publish", "5555"}, 2, "give recordings to replay"},
      {{"capture", walk, "--session", "a/b", "--publish", "5555"}, 2, "session 'a/b': expected 1-64 characters"},
      {{"sessions"}, 2, "error: "},
      {{"inspect", "/no/such/walk.trc"}, 1, "error: /no/such/walk.trc: no such file"},
      {{"model", "show", walk}, 1, "error: " + walk + ": not an aspace model file"},
      {{"--help"}, 0, ""},
      {{"--version"}, 0, ""},
  };
  for (const auto& c : cases) {
    const CommandRun r = run(c.args);
    std::string shown;
    for (const auto& a : c.args) shown += a + " ";
    EXPECT_EQ(r.status, c.status) << shown << ": " << r.err;
    EXPECT_NE((r.err + r.out).find(c.message), std::string::npos) << shown << ": expected '" << c.message << "' in " << r.err;
  }
  // listen's own status: 3 when --count is not reached before --timeout (README).
  const CommandRun listen = run({"listen", ep(freePortPair()), "--count", "5", "--timeout", "0.3", "--no-state"});
  EXPECT_EQ(listen.status, 3) << listen.err;
}
}  // namespace ASPACE_TEST_FILE
