#pragma once
// A file's bytes in and out, for tests that damage, copy or compare files (one copy for every
// test folder: the hardening campaign, the replay tests and the command-line fixtures).
#include <fstream>
#include <sstream>
#include <string>

namespace aspace::testing {

/// The whole file; empty when it cannot be read (the test's own assertions say what was expected).
inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replaces the file with `bytes`.
inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace aspace::testing
