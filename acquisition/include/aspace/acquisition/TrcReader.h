#pragma once
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads OpenSim TRC marker files (tab separated; header keys; blanks for missing markers).
class TrcReader {
 public:
  /// Throws ReadError("FILE: reason").
  static Recording read(const std::string& path);
};

}  // namespace aspace::acquisition
