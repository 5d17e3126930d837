#include "aspace/stream/RealtimePriority.h"

#include <sched.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace aspace::stream {

void RealtimePriority::apply(int priority) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi)
    throw std::runtime_error("real-time priority " + std::to_string(priority) + " out of range: SCHED_FIFO takes " +
                             std::to_string(lo) + " to " + std::to_string(hi));
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    const int err = errno;
    throw std::runtime_error("cannot run under SCHED_FIFO at priority " + std::to_string(priority) + ": " +
                             std::strerror(err) +
                             (err == EPERM ? " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at least the priority)" : ""));
  }
}

}  // namespace aspace::stream
