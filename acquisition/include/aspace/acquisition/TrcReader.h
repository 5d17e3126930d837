#pragma once
// TrcReader — OpenSim/Motion Analysis TRC marker files: a five-line header (PathFileType; header
// keys; their values; Frame#/Time/marker labels; X1 Y1 Z1 ...), then one tab-separated row per
// frame. Blank cells are missing samples (flagged, NaN), never zeros. Positions are converted to
// metres from the file's Units; rows are trusted over header counts (a disagreement is a warning).
#include <string>
#include <string_view>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads OpenSim TRC marker files (tab separated; header keys; blanks for missing markers).
class TrcReader {
 public:
  /// Throws ReadError("FILE: reason").
  static Recording read(const std::string& path);
  /// Parses TRC text already in memory; `name` is used as Recording::file and in errors.
  static Recording parse(std::string_view text, const std::string& name);
};

}  // namespace aspace::acquisition
