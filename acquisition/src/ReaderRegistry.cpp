#include "aspace/acquisition/ReaderRegistry.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "aspace/acquisition/AmcReader.h"
#include "aspace/acquisition/BvhReader.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/TrcReader.h"

namespace aspace::acquisition {
namespace {

constexpr std::string_view kC3d[] = {".c3d"};
constexpr std::string_view kTrc[] = {".trc"};
constexpr std::string_view kAmc[] = {".amc"};
constexpr std::string_view kBvh[] = {".bvh"};

// C3D: byte 1 of the header block is the 0x50 key, byte 0 the parameter block (usually 2).
bool isC3d(std::string_view h) { return h.size() >= 2 && static_cast<unsigned char>(h[1]) == 0x50 && h[0] >= 1; }
bool isTrc(std::string_view h) { return h.starts_with("PathFileType"); }
bool isAmc(std::string_view h) { return h.starts_with("#!OML:ASF") || h.starts_with(":FULLY-SPECIFIED"); }
bool isBvh(std::string_view h) { return h.starts_with("HIERARCHY"); }

Recording readC3d(const std::string& path, const ReadOptions&) { return C3dReader::read(path); }
Recording readTrc(const std::string& path, const ReadOptions&) { return TrcReader::read(path); }
Recording readAmc(const std::string& path, const ReadOptions& o) { return AmcReader::read(path, o.asf_path); }
Recording readBvh(const std::string& path, const ReadOptions&) { return BvhReader::read(path); }

const std::array<RecordingFormat, 4> kFormats{{
    {"c3d", kC3d, isC3d, readC3d},
    {"trc", kTrc, isTrc, readTrc},
    {"amc", kAmc, isAmc, readAmc},
    {"bvh", kBvh, isBvh, readBvh},
}};

}  // namespace

std::span<const RecordingFormat> ReaderRegistry::formats() { return kFormats; }

const RecordingFormat* ReaderRegistry::byExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const RecordingFormat& f : kFormats)
    if (std::find(f.extensions.begin(), f.extensions.end(), ext) != f.extensions.end()) return &f;
  return nullptr;
}

const RecordingFormat* ReaderRegistry::byContent(std::string_view head) {
  for (const RecordingFormat& f : kFormats)
    if (f.recognises(head)) return &f;
  return nullptr;
}

std::string ReaderRegistry::extensionList() {
  std::string s;
  std::size_t n = 0, total = 0;
  for (const RecordingFormat& f : kFormats) total += f.extensions.size();
  for (const RecordingFormat& f : kFormats)
    for (std::string_view e : f.extensions) {
      ++n;
      s += (n == 1 ? "" : n == total ? " or " : ", ") + std::string(e);
    }
  return s;
}

}  // namespace aspace::acquisition
