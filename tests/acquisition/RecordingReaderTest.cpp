// readRecording dispatch on the real files of each format, content sniffing, errors, and the
// cross-format pair Gait.c3d / Gait.trc (same trial; SOURCES.md: agree within ~1 mm).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/ReaderRegistry.h"
#include "aspace/acquisition/RecordingReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;
using ::testing::HasSubstr;

namespace {
const std::string kData = ASPACE_DATA_DIR;

std::string errorOf(const std::string& path, const ReadOptions& options = {}) {
  try {
    readRecording(path, options);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(RecordingReader, DispatchesByExtension) {
  EXPECT_EQ(readRecording(kData + "/trc/opensim/subject01_walk1.trc").format, "trc");
  EXPECT_EQ(readRecording(kData + "/bvh/cmu/131_01.bvh").frameCount(), 994);
  const Recording c3d = readRecording(kData + "/c3d/btk/561xxa01_anonym.C3D");  // upper-case extension
  EXPECT_EQ(c3d.format, "c3d");
  const Recording amc = readRecording(kData + "/amc/cmu/02_01.amc");  // finds 02.asf
  EXPECT_EQ(amc.format, "amc");
  EXPECT_EQ(amc.frameCount(), 343);
  // A named skeleton is used instead: 12.asf has other bone lengths, so the feet move.
  ReadOptions other;
  other.asf_path = kData + "/amc/cmu/12.asf";
  const Recording withOther = readRecording(kData + "/amc/cmu/02_01.amc", other);
  const int toe = amc.markers.indexOf("ltoes");
  EXPECT_GT((withOther.markers.position(0, toe) - amc.markers.position(0, toe)).norm(), 0.02);
  EXPECT_EQ(withOther.markers.position(0, 0), amc.markers.position(0, 0));  // root is the AMC translation
}

TEST(RecordingReader, SniffsContentWhenTheExtensionSaysNothing) {
  const auto copy = std::filesystem::temp_directory_path() / ("aspace_sniff_" + std::to_string(::getpid()) + ".dat");
  std::filesystem::copy_file(kData + "/trc/opensim/subject01_walk1.trc", copy,
                             std::filesystem::copy_options::overwrite_existing);
  const Recording r = readRecording(copy.string());
  std::filesystem::remove(copy);
  EXPECT_EQ(r.format, "trc");
  EXPECT_EQ(r.frameCount(), 151);
}

TEST(RecordingReader, Errors) {
  EXPECT_EQ(errorOf(kData + "/SOURCES.md"), kData + "/SOURCES.md: unsupported format; expected .c3d, .trc, .amc or .bvh");
  EXPECT_EQ(errorOf(kData + "/nothing.trc"), kData + "/nothing.trc: no such file");
  EXPECT_THAT(errorOf(kData + "/trc"), HasSubstr("is a directory"));
  ReadOptions missing;
  missing.asf_path = kData + "/amc/cmu/99.asf";
  EXPECT_THAT(errorOf(kData + "/amc/cmu/02_01.amc", missing), HasSubstr("99.asf: no such file"));
}

TEST(RecordingReader, GaitC3dAndTrcAgree) {
  const Recording trc = readRecording(kData + "/trc/btk/Gait.trc");
  const Recording c3d = readRecording(kData + "/c3d/btk/Gait.c3d");
  ASSERT_EQ(trc.frameCount(), c3d.frameCount());
  EXPECT_EQ(trc.rate(), c3d.rate());
  // The exports name markers differently (R.Shoulder / RSHO) but keep their order.
  ASSERT_EQ(trc.markers.markerCount(), c3d.markers.markerCount());
  EXPECT_EQ(trc.markers.labels[0], "R.Shoulder");
  EXPECT_EQ(c3d.markers.labels[0], "RSHO");
  std::vector<double> distances;
  for (int m = 0; m < trc.markers.markerCount(); ++m)
    for (int f = 0; f < trc.frameCount(); ++f) {
      if (trc.markers.isMissing(f, m) || c3d.markers.isMissing(f, m)) continue;
      distances.push_back((trc.markers.position(f, m) - c3d.markers.position(f, m)).norm());
    }
  ASSERT_EQ(distances.size(), 5515u);  // samples valid in both files
  std::sort(distances.begin(), distances.end());
  // SOURCES.md: agree within ~1 mm. Measured: median 0.72 mm, largest 8.4 mm (R.Ankle in fast swing).
  std::printf("[ figure ] Gait.trc vs Gait.c3d: %zu samples, median %.2f mm, max %.2f mm\n", distances.size(),
              distances[distances.size() / 2] * 1000, distances.back() * 1000);
  EXPECT_LT(distances[distances.size() / 2], 0.001);
  EXPECT_LT(distances.back(), 0.01);
}

TEST(ReaderRegistry, OneRowPerFormatRecognisingRealFiles) {
  // The table: every format once, found by any-case extension, and by the first bytes of a real
  // file of its kind (and of no other kind).
  const std::vector<std::pair<std::string, std::string>> real = {
      {"c3d", kData + "/c3d/btk/Gait.c3d"},
      {"trc", kData + "/trc/btk/Gait.trc"},
      {"amc", kData + "/amc/cmu/07_01.amc"},
      {"bvh", kData + "/bvh/cmu/131_01.bvh"}};
  ASSERT_EQ(ReaderRegistry::formats().size(), real.size());
  for (const auto& [name, path] : real) {
    const RecordingFormat* by_ext = ReaderRegistry::byExtension("some/Trial." + name);
    ASSERT_NE(by_ext, nullptr) << name;
    EXPECT_EQ(by_ext->name, name);
    std::ifstream in(path, std::ios::binary);
    char head[ReaderRegistry::kHeadBytes] = {};
    in.read(head, sizeof head);
    const std::string_view bytes(head, static_cast<std::size_t>(in.gcount()));
    int recognised = 0;
    for (const RecordingFormat& f : ReaderRegistry::formats()) recognised += f.recognises(bytes);
    EXPECT_EQ(recognised, 1) << path;
    ASSERT_NE(ReaderRegistry::byContent(bytes), nullptr) << path;
    EXPECT_EQ(ReaderRegistry::byContent(bytes)->name, name) << path;
  }
  EXPECT_EQ(ReaderRegistry::byExtension("walk.C3D")->name, "c3d");
  EXPECT_EQ(ReaderRegistry::byExtension("walk.mot"), nullptr);
  EXPECT_EQ(ReaderRegistry::byContent("Motion file"), nullptr);
  EXPECT_EQ(ReaderRegistry::extensionList(), ".c3d, .trc, .amc or .bvh");
}
}  // namespace ASPACE_TEST_FILE
