#pragma once
// StateClient: asks a StateServer for the current state of every session (or of one) and decodes
// it with the same rules as a Subscriber. Use it right after connecting a Subscriber: take the
// snapshot, then apply only live messages newer than it (by sequence).
#include <string>
#include <string_view>
#include <vector>
#include <zmq.hpp>

#include "aspace/stream/WireCodec.h"

namespace aspace::stream {

enum class SnapshotStatus { Ok, Timeout, BadReply };

class StateClient {
 public:
  explicit StateClient(zmq::context_t& context) : context_(context) {}

  /// Requests a snapshot from `endpoint` and waits up to timeout_ms. Valid entries are appended to
  /// `out`; invalid ones are counted in codec() and skipped. Never throws on a bad reply.
  SnapshotStatus fetch(std::string_view endpoint, std::string_view session, int timeout_ms,
                       std::vector<Envelope>& out);

  const WireCodec& codec() const { return codec_; }
  const std::string& lastError() const { return error_; }

 private:
  zmq::context_t& context_;
  WireCodec codec_;
  std::string error_;
};

}  // namespace aspace::stream
