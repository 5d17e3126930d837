// Fuzzes the monitor's SessionBoard with whatever the wire codec accepts: input = records of
// [topic length byte][topic][payload length, 2 bytes little endian][payload]. Every decoded message
// is applied (SessionInfos with any labels, frames of any size, events of any kind), and every few a
// snapshot with every session watched is taken: no crash, and every JSON piece the board writes
// (rows, details, events) parses as JSON.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "aspace/monitor/SessionBoard.h"
#include "aspace/stream/WireCodec.h"

namespace {
void mustParse(const aspace::monitor::SharedText& text) {
  if (text && !nlohmann::json::accept(*text)) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aspace::monitor::BoardLimits limits;
  limits.overview_interval_s = 0;  // rebuild every row every snapshot
  aspace::monitor::SessionBoard board(limits);
  aspace::stream::WireCodec codec;
  aspace::stream::Envelope envelope;
  std::set<std::string, std::less<>> watched;
  std::size_t at = 0;
  std::int64_t now = 1'000'000'000;
  int applied = 0;
  auto snapshot = [&] {
    for (const auto& name : board.names()) watched.insert(name);
    const auto snap = board.snapshot(now, watched, nullptr);
    for (const auto& s : snap->sessions) {
      mustParse(s.row);
      mustParse(s.detail);
      mustParse(s.labels);
      if (s.events)
        for (const auto& e : *s.events) mustParse(e.json);
    }
  };
  while (at < size) {
    const std::size_t topic_size = std::min<std::size_t>(data[at], size - at - 1);
    const std::string_view topic(reinterpret_cast<const char*>(data + at + 1), topic_size);
    at += 1 + topic_size;
    std::size_t payload_size = 0;
    if (at + 2 <= size) payload_size = data[at] | (std::size_t(data[at + 1]) << 8);
    at = std::min(size, at + 2);
    payload_size = std::min(payload_size, size - at);
    const std::string_view payload(reinterpret_cast<const char*>(data + at), payload_size);
    at += payload_size;
    if (codec.decode(topic, payload, envelope) != aspace::stream::DecodeStatus::Ok) continue;
    board.apply(envelope, now += 33'000'000);
    if (++applied % 4 == 0) snapshot();
  }
  snapshot();
  return 0;
}
