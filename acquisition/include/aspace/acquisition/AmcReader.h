#pragma once
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads an ASF skeleton + AMC motion (CMU and Vicon/Blade dialects) and computes joint positions by
/// forward kinematics; each bone's distal end becomes a marker labelled with the bone name, plus
/// "root" for the root position. Rate: 120 Hz unless the file says otherwise (CMU data are 120 Hz).
class AmcReader {
 public:
  /// `asf_path` empty: the .asf beside the AMC with the same stem, or the CMU subject stem
  /// (07_06.amc -> 07.asf). Throws ReadError("FILE: reason").
  static Recording read(const std::string& amc_path, const std::string& asf_path = {});
};

}  // namespace aspace::acquisition
