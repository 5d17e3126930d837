#pragma once
// TrcWriter: writes a Recording as an OpenSim TRC marker file (tab separated: PathFileType line,
// header keys and values, Frame#/Time/labels, X1 Y1 Z1..., a blank line, one row per frame; blank
// cells for missing samples). OpenSim's ground frame has Y up, so coordinates are turned by a
// proper rotation (axes swapped and one negated, exact in floating point) from the recording's up
// axis (Recording::declared_up_axis; 'y' or 0 = unchanged, 'z': (x, y, z) -> (x, z, -y), 'x':
// (x, y, z) -> (y, x, -z)). Units "m", values with 9 significant digits, so float samples come back
// exactly. Labels lose tabs and line breaks (replaced by '_'), which TRC cannot hold.
#include <array>
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

class TrcWriter {
 public:
  /// The file's text. Throws std::invalid_argument when the recording has no positive rate or its
  /// arrays disagree with its labels.
  static std::string encode(const Recording& recording, const std::string& file_name);
  /// Writes encode() to `path`. Throws std::runtime_error naming the file on I/O failure.
  static void write(const Recording& recording, const std::string& path);
  /// Rows of the rotation taking the recording's axes to OpenSim's (Y up): OpenSim axis i is
  /// sign[i] * recording axis index[i].
  struct Rotation {
    std::array<int, 3> index{0, 1, 2};
    std::array<int, 3> sign{1, 1, 1};
  };
  static Rotation toYUp(char up_axis);
  /// `label` with tabs, CR and LF replaced by '_'.
  static std::string cleanLabel(const std::string& label);
};

}  // namespace aspace::acquisition
