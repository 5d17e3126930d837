#pragma once
// RealtimePriority: runs the calling process under SCHED_FIFO, as a capture server on a core of its
// own would. With thousands of sessions the online stage's latency tail comes from sharing its CPU
// with ordinary tasks (docs/capacity.md §4c); a real-time priority removes that. The stage only
// blocks in zmq_poll, so it cannot starve the CPU by spinning. Call before creating the ZeroMQ
// context: its I/O thread inherits the policy.
namespace aspace::stream {

class RealtimePriority {
 public:
  /// SCHED_FIFO at `priority` (1–99) for this process. Throws std::runtime_error naming the policy,
  /// the priority and the reason (for example: needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at
  /// least the priority).
  static void apply(int priority);
};

}  // namespace aspace::stream
