#pragma once
// SessionRecorder: subscribes to one or more publishers and appends every valid wire message
// (session info, marker frames, phase states, phase events) to a session file, exactly as received
// and stamped with its receive time. Bounded loss: a record reaches the kernel (and, with sync, the
// disk) no later than flush_interval after it arrived, so a kill -9 loses at most that much.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/Subscriber.h"

namespace aspace::replay {

struct RecorderOptions {
  std::vector<std::string> endpoints;  ///< publishers to connect to
  std::vector<std::string> sessions;   ///< record only these sessions (empty = all)
  double flush_interval_s = 1.0;       ///< the loss bound; > 0
  bool overwrite = false;
  bool sync = true;
  std::string model_path;              ///< model file to embed (empty = none)
  int receive_hwm = 100000;
};

struct RecorderCounters {
  std::uint64_t received = 0;   ///< multipart messages taken from the socket
  std::uint64_t recorded = 0;   ///< written as records
  std::uint64_t rejected = 0;   ///< not a valid [topic, payload] of our schema (not recorded)
  std::uint64_t filtered = 0;   ///< valid, but of a session not asked for
};

class SessionRecorder {
 public:
  /// Creates the file (SessionWriter rules), embeds the model, connects. Throws SessionError or
  /// std::runtime_error naming the file / endpoint.
  SessionRecorder(zmq::context_t& context, const std::string& path, RecorderOptions options);

  /// Receives for up to max_wait_ms (less when a flush falls due), recording what arrives, and
  /// flushes when due. Returns false when interrupted by a signal.
  bool step(int max_wait_ms);
  /// Steps until ShutdownSignal is requested or `keep_going` returns false, then closes.
  void run(const std::function<bool()>& keep_going = {});
  /// Flushes and writes the index, summary and footer.
  void close() { writer_.close(); }

  const RecorderCounters& counters() const { return counters_; }
  const SessionWriter& writer() const { return writer_; }
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  bool wanted(const std::string& session) const;
  void flushIfDue(std::int64_t now_ns);
  RecorderOptions options_;
  SessionWriter writer_;
  stream::Subscriber subscriber_;
  stream::WireCodec codec_;
  stream::Envelope envelope_;
  zmq::message_t topic_, payload_, extra_;
  std::int64_t flush_interval_ns_;
  RecorderCounters counters_;
  std::string last_rejection_;
};

}  // namespace aspace::replay
