#pragma once
// C3dHeader — the first 512-byte block of a C3D file: pointers to the parameter and data sections,
// counts, scale, rate and the (at most 18) header events. Numbers are decoded for the processor
// named by the parameter section, so the header is read after the processor byte.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "aspace/acquisition/C3dNumberDecoder.h"

namespace aspace::acquisition {

struct C3dHeader {
  static constexpr std::size_t block_size = 512;
  static constexpr std::uint16_t event_key = 0x3039;  // word 150: 4-character header events present

  int parameter_block = 0;       ///< word 1 low byte, 1-based block number
  int point_count = 0;           ///< word 2
  int analog_per_frame = 0;      ///< word 3: analog samples (all channels) per 3-D frame
  int first_frame = 0;           ///< word 4 (unsigned 16-bit)
  int last_frame = 0;            ///< word 5 (unsigned 16-bit; 65535 when the real count is larger)
  float scale = 0.0f;            ///< words 7-8; negative = float storage
  int data_start_block = 0;      ///< word 9, 1-based
  int analog_samples_per_frame = 0;  ///< word 10: samples per channel per 3-D frame
  float rate_hz = 0.0f;          ///< words 11-12

  struct Event {
    std::string label;
    float time_s = 0.0f;
  };
  std::vector<Event> events;  ///< header events (key 0x3039), empty otherwise

  /// Analog channels = analog_per_frame / analog_samples_per_frame (0 when either is 0).
  int analogChannels() const {
    return analog_samples_per_frame > 0 ? analog_per_frame / analog_samples_per_frame : 0;
  }
  /// Decodes `block` (at least 512 bytes).
  static C3dHeader parse(std::span<const std::uint8_t> block, const C3dNumberDecoder& decoder);
};

}  // namespace aspace::acquisition
