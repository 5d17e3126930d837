// RealtimePriority: SCHED_FIFO for the online stage's process, or an error that says why not.
// Run in a child process so the test runner keeps its own scheduling.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "aspace/stream/RealtimePriority.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::stream::RealtimePriority;

TEST(RealtimePriority, OutOfRangePriorityNamesTheRange) {
  try {
    RealtimePriority::apply(0);
    FAIL() << "priority 0 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("SCHED_FIFO"), std::string::npos) << e.what();
  }
}

TEST(RealtimePriority, AppliesFifoOrSaysWhyNot) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    std::string report;
    try {
      RealtimePriority::apply(5);
      sched_param p{};
      sched_getparam(0, &p);
      report = sched_getscheduler(0) == SCHED_FIFO && p.sched_priority == 5 ? "fifo" : "not applied";
    } catch (const std::runtime_error& e) {
      report = std::string("error: ") + e.what();
    }
    (void)!::write(fds[1], report.data(), report.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  char buffer[512] = {};
  const ssize_t n = ::read(fds[0], buffer, sizeof buffer - 1);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_GT(n, 0);
  const std::string report(buffer, static_cast<std::size_t>(n));
  // Either it ran under SCHED_FIFO 5, or the error names the policy, the priority and the reason.
  if (report != "fifo") {
    EXPECT_EQ(report.rfind("error: cannot run under SCHED_FIFO at priority 5: ", 0), 0u) << report;
  }
  std::printf("%s\n", report.c_str());
}
}  // namespace ASPACE_TEST_FILE
