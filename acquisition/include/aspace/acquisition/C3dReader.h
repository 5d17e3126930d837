#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads C3D files (Intel, DEC, SGI/MIPS; int16 and float storage) into a Recording.
/// Written from the format's public description; reads point data in blocks.
class C3dReader {
 public:
  /// Reads a file. Throws ReadError("FILE: reason") on anything it cannot read correctly.
  static Recording read(const std::string& path);
  /// Reads from memory; `name` is used in error messages and as Recording::file.
  static Recording read(std::span<const std::uint8_t> bytes, const std::string& name);
};

}  // namespace aspace::acquisition
