#pragma once
// WireCodec: [topic, payload] <-> typed messages. Decoding never throws on bytes from the wire:
// unreadable topics or payloads count as garbage, readable messages of another schema major (or
// whose session disagrees with the topic) count as wrong-schema; both are skipped by callers.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "aspace/stream/Topic.h"
#include "aspace/wire.pb.h"

namespace aspace::stream {

using WireMessage = std::variant<proto::SessionInfo, proto::MarkerFrame, proto::PhaseState, proto::PhaseEvent>;

/// One decoded message with its topic.
struct Envelope {
  Topic topic;
  WireMessage message;
};

enum class DecodeStatus { Ok, Garbage, WrongSchema };

struct WireCounters {
  std::uint64_t decoded = 0;
  std::uint64_t garbage = 0;       ///< not [valid topic, parseable payload]
  std::uint64_t wrong_schema = 0;  ///< parseable, but another major or a session/topic mismatch
};

class WireCodec {
 public:
  static constexpr std::uint32_t kMajor = 1;
  static constexpr std::uint32_t kMinor = 4;  // 1.1: FootEvent; 1.2: LatencyRecord.arrived_ns;
                                              // 1.3: pass, frame_sequence, first_after_acquisition;
                                              // 1.4: SessionInfo.marker_set_json (wire.proto)
  /// First minor whose outputs carry PhaseState.pass and PhaseEvent.frame_sequence/pass: older
  /// messages lack them (read as 0), so readers must not trust them below this.
  static constexpr std::uint32_t kMinorWithPass = 3;

  /// Sets the schema version field of an outgoing message.
  template <class M>
  static void stamp(M& message) {
    message.mutable_schema()->set_major(kMajor);
    message.mutable_schema()->set_minor(kMinor);
  }
  /// The topic kind a message travels on.
  static TopicKind kindOf(const proto::SessionInfo&) { return TopicKind::Session; }
  static TopicKind kindOf(const proto::MarkerFrame&) { return TopicKind::Frames; }
  static TopicKind kindOf(const proto::PhaseState&) { return TopicKind::Phase; }
  static TopicKind kindOf(const proto::PhaseEvent&) { return TopicKind::Events; }

  /// Decodes into `out` (reusing its storage when the kind repeats: a warm envelope decodes a
  /// frame without allocating). Counts the outcome. A decoded message's latency sub-message is
  /// always present (zeros when the payload had none); its schema is the payload's.
  DecodeStatus decode(std::string_view topic, std::string_view payload, Envelope& out);
  /// Counts a message that could not even be split into [topic, payload].
  void countGarbage(std::string reason);

  const WireCounters& counters() const { return counters_; }
  /// Why the last message was rejected ("" if none was).
  const std::string& lastError() const { return last_error_; }

 private:
  DecodeStatus reject(DecodeStatus status, std::string reason);
  WireCounters counters_;
  std::string last_error_;
};

/// The session name carried inside any wire message.
const std::string& sessionOf(const WireMessage& message);

/// The lower-case name of a TrackingStatus value as tools print it ("acquiring", "locked",
/// "coasting", "lost"; anything else "unspecified").
const char* trackingStatusName(int status);

}  // namespace aspace::stream
