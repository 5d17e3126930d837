#pragma once
// AmcReader — Acclaim motion (AMC) + skeleton (ASF) → marker trajectories by forward kinematics.
// Each bone's distal end becomes a marker labelled with the bone name, plus "root" for the root
// position, in bone evaluation order (root, then parents before children). Positions in metres
// (ASF length units are inches / length multiplier: CMU 0.45 → 0.05644 m per unit); Y-up.
#include <string>
#include <string_view>

#include "aspace/acquisition/AsfSkeleton.h"
#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads an ASF skeleton + AMC motion (CMU and Vicon/Blade dialects) and computes joint positions by
/// forward kinematics; each bone's distal end becomes a marker labelled with the bone name, plus
/// "root" for the root position. Rate: `:SAMPLES-PER-SECOND N`, `# rate N`, or a header comment
/// such as `# Frame Rate: 200.000 fps` (Vicon Blade / BodyLanguage); when the file states none,
/// 120 Hz (the CMU rate) with Recording::rate_assumed set and a warning.
class AmcReader {
 public:
  /// Rate used when the AMC states none.
  static constexpr double kDefaultRateHz = 120.0;

  /// `asf_path` empty: the .asf beside the AMC with the same stem, or the CMU subject stem
  /// (07_06.amc -> 07.asf). Throws ReadError("FILE: reason").
  static Recording read(const std::string& amc_path, const std::string& asf_path = {});
  /// Parses AMC text already in memory against `skeleton`; `name` is used as Recording::file.
  static Recording parse(std::string_view amc_text, const std::string& name, const AsfSkeleton& skeleton);
  /// The skeleton read() would use for `amc_path` when no ASF is named; throws ReadError listing
  /// the paths tried when none exists.
  static std::string findSkeleton(const std::string& amc_path);
};

}  // namespace aspace::acquisition
