#pragma once
// C3dWriter: writes a Recording as a standard C3D file — Intel byte order, float storage, 512-byte
// blocks: header, parameter section (POINT, ANALOG, EVENT, EVENT_CONTEXT, SUBJECTS, MANUFACTURER,
// TRIAL groups), then the point frames. Header and parameters agree by the C3D manual's rules
// (docs/exports.md lists them; tests/acquisition/C3dConformanceTest.cpp checks each). Coordinates
// are stored in metres (POINT:UNITS "m") so float samples round-trip bit-exactly; POINT:SCALE is
// -0.001, i.e. residuals are stored in whole millimetres (0..255). POINT:X_SCREEN/Y_SCREEN follow
// Recording::declared_up_axis (Y_SCREEN = the up axis). No analog channels. Events go to the EVENT
// group (LABELS, CONTEXTS, DESCRIPTIONS, SUBJECTS, TIMES as minutes + seconds, ICON_IDS) and the
// first 18 also to the header event table.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

class C3dWriter {
 public:
  /// The bytes of the C3D file. Throws std::invalid_argument when the recording cannot be stored:
  /// no valid rate, first_frame outside 1..65535, labels/columns mismatch, more than kMaxEvents events.
  static std::vector<std::uint8_t> encode(const Recording& recording);
  /// Writes encode(recording) to `path`. Throws std::runtime_error naming the file on I/O failure.
  static void write(const Recording& recording, const std::string& path);
  /// POINT:X_SCREEN / Y_SCREEN for an up axis ('x', 'y', 'z'); nullopt for 0 (none written).
  static std::optional<std::pair<std::string, std::string>> screenAxes(char up_axis);

  /// Events one file holds (EVENT dimensions are one byte).
  static constexpr std::size_t kMaxEvents = 255;
};

}  // namespace aspace::acquisition
