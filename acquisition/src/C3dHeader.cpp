#include "aspace/acquisition/C3dHeader.h"

#include <cmath>

namespace aspace::acquisition {

C3dHeader C3dHeader::parse(std::span<const std::uint8_t> block, const C3dNumberDecoder& decoder) {
  C3dHeader h;
  const std::uint8_t* b = block.data();
  auto word = [&](int n) { return decoder.uint16(b + 2 * (n - 1)); };  // 1-based 16-bit words
  h.parameter_block = b[0];
  h.point_count = word(2);
  h.analog_per_frame = word(3);
  h.first_frame = word(4);
  h.last_frame = word(5);
  h.scale = decoder.float32(b + 12);
  h.data_start_block = word(9);
  h.analog_samples_per_frame = word(10);
  h.rate_hz = decoder.float32(b + 20);
  if (word(150) == event_key) {
    const int count = word(151);
    for (int i = 0; i < count && i < 18; ++i) {
      Event e;
      e.time_s = decoder.float32(b + 304 + 4 * i);
      const char* label = reinterpret_cast<const char*>(b + 396 + 4 * i);
      std::string s(label, 4);
      while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
      while (!s.empty() && s.front() == ' ') s.erase(s.begin());
      e.label = s;
      if (std::isfinite(e.time_s)) h.events.push_back(std::move(e));
    }
  }
  return h;
}

}  // namespace aspace::acquisition
