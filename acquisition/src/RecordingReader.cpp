#include "aspace/acquisition/RecordingReader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "aspace/acquisition/AmcReader.h"
#include "aspace/acquisition/BvhReader.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TrcReader.h"

namespace aspace::acquisition {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// Format named by the first bytes, for files whose extension says nothing: "" when unknown.
std::string sniff(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  const std::string_view start(head, static_cast<std::size_t>(in.gcount()));
  if (start.starts_with("PathFileType")) return ".trc";
  if (start.starts_with("HIERARCHY")) return ".bvh";
  if (start.starts_with("#!OML:ASF") || start.starts_with(":FULLY-SPECIFIED")) return ".amc";
  // C3D: byte 1 of the header block is the 0x50 key, byte 0 the parameter block (usually 2).
  if (start.size() >= 2 && static_cast<unsigned char>(start[1]) == 0x50 && start[0] >= 1)
    return ".c3d";
  return "";
}

}  // namespace

Recording readRecording(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ReadError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw ReadError(path, "is a directory, expected a recording file");
  std::string ext = lowerExtension(path);
  if (ext != ".c3d" && ext != ".trc" && ext != ".amc" && ext != ".bvh") ext = sniff(path);
  if (ext == ".c3d") return C3dReader::read(path);
  if (ext == ".trc") return TrcReader::read(path);
  if (ext == ".amc") return AmcReader::read(path, options.asf_path);
  if (ext == ".bvh") return BvhReader::read(path);
  throw ReadError(path, "unsupported format; expected .c3d, .trc, .amc or .bvh");
}

}  // namespace aspace::acquisition
