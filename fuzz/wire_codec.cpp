// Fuzzes WireCodec::decode, the first thing wire bytes meet: input = [topic length byte][topic][payload].
// Whatever arrives must be decoded or counted as garbage / wrong-schema: no crash, no throw, no
// allocation beyond the payload's own size.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aspace/stream/WireCodec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t topic_size = std::min<std::size_t>(data[0], size - 1);
  const std::string_view topic(reinterpret_cast<const char*>(data + 1), topic_size);
  const std::string_view payload(reinterpret_cast<const char*>(data + 1 + topic_size), size - 1 - topic_size);
  aspace::stream::WireCodec codec;
  aspace::stream::Envelope envelope;
  const auto status = codec.decode(topic, payload, envelope);
  const auto& c = codec.counters();
  if (c.decoded + c.garbage + c.wrong_schema != 1) __builtin_trap();  // every message is counted once
  if (status == aspace::stream::DecodeStatus::Ok && aspace::stream::sessionOf(envelope.message) != envelope.topic.session)
    __builtin_trap();
  return 0;
}
