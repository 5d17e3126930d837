#pragma once
// ShutdownSignal: SIGINT, SIGTERM and SIGHUP set a flag that every loop polls; no work is done in
// the handler. Loops wait in zmq_poll with short timeouts so a signal is seen within ~100 ms.
#include <atomic>

namespace aspace::stream {

class ShutdownSignal {
 public:
  /// Installs the handlers (idempotent). SA_RESTART is not set so blocking calls return EINTR.
  static void install();
  static bool requested() { return flag().load(std::memory_order_relaxed); }
  /// For tests and for commands that stop themselves.
  static void request() { flag().store(true, std::memory_order_relaxed); }
  static void reset() { flag().store(false, std::memory_order_relaxed); }

 private:
  static std::atomic<bool>& flag();
};

}  // namespace aspace::stream
