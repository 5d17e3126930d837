#include "aspace/stream/WireCodec.h"

#include <google/protobuf/io/coded_stream.h>

namespace aspace::stream {

namespace {

// Marks "no schema in the payload": parsing overwrites it only when the payload carries one.
constexpr std::uint32_t kSchemaAbsent = 0xFFFFFFFFu;

// Message::Clear() deletes the schema and latency sub-messages, and parsing then allocates them
// again: two allocations per message. Instead they are kept (cleared) across messages; schema
// presence stays exact through kSchemaAbsent, an absent latency reads as zeros as proto3's
// default instance would.
template <class M>
void clearKeepingSubmessages(M& message) {
  proto::SchemaVersion* schema = message.has_schema() ? message.release_schema() : nullptr;
  proto::LatencyRecord* latency = nullptr;
  if constexpr (requires { message.release_latency(); })
    if (message.has_latency()) latency = message.release_latency();
  message.Clear();
  if (!schema) schema = new proto::SchemaVersion();  // first message of this kind only
  schema->Clear();
  schema->set_major(kSchemaAbsent);
  message.set_allocated_schema(schema);
  if constexpr (requires { message.release_latency(); })
    if (latency) {
      latency->Clear();
      message.set_allocated_latency(latency);
    }
}

template <class M>
DecodeStatus parseInto(WireMessage& slot, std::string_view payload, std::string& why) {
  if (!std::holds_alternative<M>(slot)) slot.emplace<M>();
  M& message = std::get<M>(slot);
  clearKeepingSubmessages(message);
  google::protobuf::io::CodedInputStream input(reinterpret_cast<const std::uint8_t*>(payload.data()),
                                               static_cast<int>(payload.size()));
  if (!message.MergeFromCodedStream(&input) || !input.ConsumedEntireMessage()) {
    why = "payload is not a valid protobuf " + message.GetTypeName();
    return DecodeStatus::Garbage;
  }
  if (message.schema().major() == kSchemaAbsent) {
    why = message.GetTypeName() + " without schema version (expected major " +
          std::to_string(WireCodec::kMajor) + ")";
    return DecodeStatus::WrongSchema;
  }
  if (message.schema().major() != WireCodec::kMajor) {
    why = message.GetTypeName() + " schema major " + std::to_string(message.schema().major()) +
          ", expected " + std::to_string(WireCodec::kMajor);
    return DecodeStatus::WrongSchema;
  }
  return DecodeStatus::Ok;
}

}  // namespace

const std::string& sessionOf(const WireMessage& message) {
  return std::visit([](const auto& m) -> const std::string& { return m.session(); }, message);
}

DecodeStatus WireCodec::reject(DecodeStatus status, std::string reason) {
  if (status == DecodeStatus::Garbage) ++counters_.garbage;
  else ++counters_.wrong_schema;
  last_error_ = std::move(reason);
  return status;
}

void WireCodec::countGarbage(std::string reason) { reject(DecodeStatus::Garbage, std::move(reason)); }

DecodeStatus WireCodec::decode(std::string_view topic, std::string_view payload, Envelope& out) {
  const auto parsed = Topic::parseView(topic);
  if (!parsed) {
    std::string shown(topic.substr(0, 40));
    for (char& c : shown)
      if (c < 32 || c > 126) c = '?';
    return reject(DecodeStatus::Garbage, "topic '" + shown + "' is not <frames|phase|events|session>/<session>");
  }
  std::string why;
  DecodeStatus status = DecodeStatus::Garbage;
  switch (parsed->kind) {
    case TopicKind::Session: status = parseInto<proto::SessionInfo>(out.message, payload, why); break;
    case TopicKind::Frames: status = parseInto<proto::MarkerFrame>(out.message, payload, why); break;
    case TopicKind::Phase: status = parseInto<proto::PhaseState>(out.message, payload, why); break;
    case TopicKind::Events: status = parseInto<proto::PhaseEvent>(out.message, payload, why); break;
  }
  if (status != DecodeStatus::Ok) return reject(status, std::string(topic) + ": " + why);
  // A payload of another type often parses "successfully" as unknown fields; the session field is
  // then empty or different, which is how such mix-ups are caught.
  if (sessionOf(out.message) != parsed->session)
    return reject(DecodeStatus::WrongSchema, std::string(topic) + ": payload session '" +
                                                 sessionOf(out.message).substr(0, 64) + "' does not match the topic");
  out.topic.kind = parsed->kind;
  out.topic.session.assign(parsed->session);  // reuses the envelope's capacity: no allocation per message
  ++counters_.decoded;
  return DecodeStatus::Ok;
}

const char* trackingStatusName(int status) {
  switch (status) {
    case proto::TRACKING_ACQUIRING: return "acquiring";
    case proto::TRACKING_LOCKED: return "locked";
    case proto::TRACKING_COASTING: return "coasting";
    case proto::TRACKING_LOST: return "lost";
    default: return "unspecified";
  }
}

}  // namespace aspace::stream
