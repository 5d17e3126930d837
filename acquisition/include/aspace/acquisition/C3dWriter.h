#pragma once
// C3dWriter: writes a Recording as a standard C3D file — Intel byte order, float storage, 512-byte
// blocks: header, parameter section (POINT, ANALOG, EVENT, SUBJECTS, MANUFACTURER groups), then the
// point frames. Coordinates are stored in metres (POINT:UNITS "m") so float samples round-trip
// bit-exactly; POINT:SCALE is -0.001, i.e. residuals are stored in whole millimetres (0..255).
// Events go to the EVENT group (LABELS, CONTEXTS, DESCRIPTIONS, TIMES as minutes + seconds) and
// the first 18 also to the header event table.
#include <cstdint>
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

class C3dWriter {
 public:
  /// The bytes of the C3D file. Throws std::invalid_argument when the recording cannot be stored:
  /// no valid rate, first_frame outside 1..65535, labels/columns mismatch.
  static std::vector<std::uint8_t> encode(const Recording& recording);
  /// Writes encode(recording) to `path`. Throws std::runtime_error naming the file on I/O failure.
  static void write(const Recording& recording, const std::string& path);
};

}  // namespace aspace::acquisition
