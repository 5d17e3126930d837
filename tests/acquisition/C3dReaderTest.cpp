// Golden-value tests of C3dReader on the real recordings in data/ (see data/SOURCES.md).
#include "aspace/acquisition/C3dReader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "aspace/acquisition/C3dHeader.h"
#include "aspace/acquisition/ReadError.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::acquisition::C3dHeader;
using aspace::acquisition::C3dNumberDecoder;
using aspace::acquisition::C3dProcessor;
using aspace::acquisition::C3dReader;
using aspace::acquisition::ReadError;
using aspace::acquisition::Recording;

namespace {

std::string dataPath(const std::string& rel) { return std::string(ASPACE_DATA_DIR) + "/" + rel; }
Recording readData(const std::string& rel) { return C3dReader::read(dataPath(rel)); }

bool hasWarningContaining(const Recording& r, const std::string& text) {
  return std::any_of(r.warnings.begin(), r.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// Largest coordinate difference (metres) between two recordings of the same trial; fails on any
// difference in layout or in which samples are missing.
double maxDifference(const Recording& a, const Recording& b) {
  EXPECT_EQ(a.frameCount(), b.frameCount());
  EXPECT_EQ(a.markers.labels, b.markers.labels);
  if (a.frameCount() != b.frameCount() || a.markers.markerCount() != b.markers.markerCount()) return INFINITY;
  double worst = 0;
  int missing_mismatch = 0;
  for (int f = 0; f < a.frameCount(); ++f)
    for (int m = 0; m < a.markers.markerCount(); ++m) {
      if (a.markers.isMissing(f, m) != b.markers.isMissing(f, m)) {
        ++missing_mismatch;
        continue;
      }
      if (a.markers.isMissing(f, m)) continue;
      worst = std::max(worst, (a.markers.position(f, m) - b.markers.position(f, m)).cwiseAbs().maxCoeff());
    }
  EXPECT_EQ(missing_mismatch, 0) << a.file << " vs " << b.file;
  return worst;
}

int missingCount(const Recording& r) {
  int n = 0;
  for (int i = 0; i < r.markers.missing.size(); ++i) n += r.markers.missing.data()[i];
  return n;
}

}  // namespace

TEST(C3dReader, Eb015piGoldenValues) {
  const Recording r = readData("c3d/c3d.org/sample01/Eb015pi.c3d");
  EXPECT_EQ(r.format, "c3d");
  EXPECT_EQ(r.processor, "intel");
  EXPECT_EQ(r.storage, "int");
  EXPECT_EQ(r.units, "mm");
  EXPECT_EQ(r.first_frame, 1);
  EXPECT_EQ(r.markers.markerCount(), 26);
  EXPECT_EQ(r.frameCount(), 450);
  EXPECT_DOUBLE_EQ(r.rate(), 50.0);
  ASSERT_EQ(r.markers.labels[0], "RFT1");
  const Eigen::Vector3d first = r.markers.position(0, 0) * 1000.0;
  EXPECT_NEAR(first.x(), 248.583, 0.001);
  EXPECT_NEAR(first.y(), 226.833, 0.001);
  EXPECT_NEAR(first.z(), 37.417, 0.001);
  // BTK's C3DFileReaderTest asserts on Eb015pi: x(frame 8) = 250.4166 mm, residual(0) = 1.3333 mm.
  EXPECT_NEAR(r.markers.position(8, 0).x() * 1000.0, 250.4166, 0.0001);
  EXPECT_NEAR(r.markers.residual(0, 0) * 1000.0, 1.3333, 0.0001);
  EXPECT_EQ(r.subject, "elizabeth baumgartner");
  EXPECT_EQ(r.declared_up_axis, 'z');
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0].label, "RIC");
  EXPECT_NEAR(r.events[0].time_s, 2.72, 1e-6);
  EXPECT_EQ(r.events[1].label, "RHS");
  EXPECT_NEAR(r.events[1].time_s, 5.40, 1e-6);
  EXPECT_EQ(r.events[2].label, "RTO");
  EXPECT_NEAR(r.events[2].time_s, 7.32, 1e-6);
  EXPECT_EQ(missingCount(r), 226);  // word 4 < 0, counted independently
}

TEST(C3dReader, Eb015piAnalogLayoutFromHeader) {
  std::ifstream in(dataPath("c3d/c3d.org/sample01/Eb015pi.c3d"), std::ios::binary);
  std::vector<std::uint8_t> block(512);
  in.read(reinterpret_cast<char*>(block.data()), 512);
  const C3dHeader h = C3dHeader::parse(block, C3dNumberDecoder(C3dProcessor::intel));
  EXPECT_EQ(h.point_count, 26);
  EXPECT_EQ(h.analogChannels(), 16);
  EXPECT_FLOAT_EQ(h.rate_hz * h.analog_samples_per_frame, 200.0f);
  EXPECT_EQ(h.first_frame, 1);
  EXPECT_EQ(h.last_frame, 450);
}

TEST(C3dReader, Eb015SixVariantsAgree) {
  const Recording ref = readData("c3d/c3d.org/sample01/Eb015pi.c3d");
  const std::map<std::string, std::pair<std::string, std::string>> variants = {
      {"pr", {"intel", "float"}}, {"si", {"mips", "int"}}, {"sr", {"mips", "float"}},
      {"vi", {"dec", "int"}},     {"vr", {"dec", "float"}}};
  for (const auto& [suffix, kind] : variants) {
    const Recording r = readData("c3d/c3d.org/sample01/Eb015" + suffix + ".c3d");
    EXPECT_EQ(r.processor, kind.first) << suffix;
    EXPECT_EQ(r.storage, kind.second) << suffix;
    EXPECT_LT(maxDifference(ref, r), 0.001e-3) << suffix;
    // Word 4 in float files must give the same residual as the int file (ezc3d #386 gets 1503 here).
    double worst_residual = 0;
    for (int f = 0; f < r.frameCount(); ++f)
      for (int m = 0; m < r.markers.markerCount(); ++m)
        worst_residual = std::max(worst_residual, double(std::abs(r.markers.residual(f, m) - ref.markers.residual(f, m))));
    EXPECT_LT(worst_residual, 0.001e-3) << suffix;
    ASSERT_EQ(r.events.size(), 3u);
    EXPECT_NEAR(r.events[0].time_s, 2.72, 1e-6) << suffix;
  }
}

TEST(C3dReader, Sample02SixVariantsAgreeWithinOneScaleUnit) {
  const Recording ref = readData("c3d/c3d.org/sample02/pc_int.c3d");
  EXPECT_EQ(ref.markers.markerCount(), 36);
  EXPECT_EQ(ref.frameCount(), 89);
  for (const char* name : {"pc_real", "dec_int", "dec_real", "sgi_int", "sgi_real"}) {
    const Recording r = readData(std::string("c3d/c3d.org/sample02/") + name + ".c3d");
    // One integer scale unit is 0.28118 mm; float variants were rounded once more when written.
    EXPECT_LT(maxDifference(ref, r), 0.2812e-3 + 0.001e-3) << name;
  }
}

TEST(C3dReader, Sample08PointerPlacementsEqualEb015piExactly) {
  const Recording ref = readData("c3d/c3d.org/sample01/Eb015pi.c3d");
  for (const char* name : {"TESTAPI", "TESTBPI", "TESTCPI", "TESTDPI"}) {
    const Recording r = readData(std::string("c3d/c3d.org/sample08/") + name + ".c3d");
    EXPECT_EQ(maxDifference(ref, r), 0.0) << name;
    EXPECT_TRUE((r.markers.residual == ref.markers.residual).all()) << name;
  }
}

// The same Gait trial exported as TRC (mm, blank cells for gaps). The TRC columns are parsed here
// with a few lines so the cross-check does not depend on the TRC reader. The TRC was processed after
// export (it fills 3250 samples the C3D marks invalid and differs most on the fast-moving foot
// markers, as a low-pass filter would), so the agreement measured is median 0.72 mm, max 8.36 mm;
// a frame offset of one gives a median of 14 mm and a decoding error far more.
TEST(C3dReader, GaitMatchesItsTrcExport) {
  const Recording c3d = readData("c3d/btk/Gait.c3d");
  ASSERT_EQ(c3d.frameCount(), 487);
  ASSERT_EQ(c3d.markers.markerCount(), 33);
  std::ifstream trc(dataPath("trc/btk/Gait.trc"));
  ASSERT_TRUE(trc);
  std::string line;
  for (int i = 0; i < 5; ++i) std::getline(trc, line);
  std::vector<double> diffs;
  int rows = 0, filled_in_trc = 0, blank_in_trc = 0;
  while (std::getline(trc, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) cells.push_back(cell);
    const int frame = std::stoi(cells.at(0));
    const int row = frame - c3d.first_frame;
    ASSERT_GE(row, 0);
    ASSERT_LT(row, c3d.frameCount());
    ++rows;
    for (int m = 0; m < 33; ++m) {
      const std::size_t col = 2 + 3 * static_cast<std::size_t>(m);
      const bool blank = col + 2 >= cells.size() || cells[col].empty();
      if (blank) {
        if (!c3d.markers.isMissing(row, m)) ++blank_in_trc;
        continue;
      }
      if (c3d.markers.isMissing(row, m)) {
        ++filled_in_trc;
        continue;
      }
      const Eigen::Vector3d t(std::stod(cells[col]), std::stod(cells[col + 1]), std::stod(cells[col + 2]));
      diffs.push_back((c3d.markers.position(row, m) * 1000.0 - t).norm());
    }
  }
  EXPECT_EQ(rows, 487);
  EXPECT_EQ(diffs.size(), 5515u);
  EXPECT_EQ(filled_in_trc, 3250);
  EXPECT_EQ(blank_in_trc, 874);  // valid in the C3D, dropped by the TRC export
  std::sort(diffs.begin(), diffs.end());
  const double median = diffs[diffs.size() / 2];
  EXPECT_NEAR(median, 0.717, 0.001);
  EXPECT_LT(diffs.back(), 8.4);
}

TEST(C3dReader, PigEventsMatchTheirEventParameters) {
  struct Ev {
    const char* label;
    const char* context;
    double t;
  };
  // EVENT:LABELS / CONTEXTS / TIMES (minutes*60 + seconds) decoded independently of this reader.
  const std::vector<Ev> pig = {
      {"Foot Strike", "Left", 3.05}, {"Foot Strike", "Left", 2.02},  {"Foot Strike", "Left", 4.05},
      {"Foot Strike", "Right", 2.54}, {"Foot Strike", "Right", 1.53}, {"Foot Strike", "Right", 3.57},
      {"Foot Strike", "Right", 4.59}, {"Foot Off", "Left", 3.66},     {"Foot Off", "Left", 2.65},
      {"Foot Off", "Right", 3.14},    {"Foot Off", "Right", 2.12},    {"Foot Off", "Right", 4.17}};
  const std::vector<Ev> nz = {{"Foot Strike", "Right", 3.133333}, {"Foot Off", "Right", 3.808333},
                              {"Foot Strike", "Right", 4.225},    {"Foot Off", "Left", 3.258333},
                              {"Foot Strike", "Left", 3.633333},  {"Foot Strike", "Left", 4.720833},
                              {"Foot Off", "Left", 4.341667}};
  const std::vector<Ev> dec = {{"Foot Strike", "Left", 0.57},     {"Foot Off", "Left", 1.1525},
                               {"Foot Strike", "Right", 1.03625}, {"Foot Off", "Right", 1.61125},
                               {"Foot Strike", "Left", 1.52},     {"Foot Strike", "Left", 2.48},
                               {"Foot Off", "Left", 2.12},        {"Foot Strike", "Right", 2.0},
                               {"Foot Off", "Right", 2.6}};
  for (const auto& [file, expected] : std::vector<std::pair<std::string, std::vector<Ev>>>{
           {"c3d/btk/PiG_Motion-FlatFoot-Full.c3d", pig},
           {"c3d/c3d.org/sample03/gait-pig-nz.c3d", nz},
           {"c3d/c3d.org/sample03/gait-pig.c3d", dec}}) {
    const Recording r = readData(file);
    ASSERT_EQ(r.events.size(), expected.size()) << file;
    const double t_first = (r.first_frame - 1) / r.rate();
    const double t_last = (r.first_frame - 1 + r.frameCount() - 1) / r.rate();
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(r.events[i].label, expected[i].label) << file << " #" << i;
      EXPECT_EQ(r.events[i].context, expected[i].context) << file << " #" << i;
      EXPECT_NEAR(r.events[i].time_s, expected[i].t, 1e-5) << file << " #" << i;
      // The file's clock: frame n at (n-1)/rate, so events fall inside the recorded frames.
      EXPECT_GE(r.events[i].time_s, t_first) << file;
      EXPECT_LE(r.events[i].time_s, t_last) << file;
    }
  }
}

TEST(C3dReader, NonZeroFirstFrames) {
  const std::map<std::string, int> first = {{"c3d/c3d.org/sample03/gait-pig-nz.c3d", 300},
                                            {"c3d/c3d.org/sample26/Capture0002.c3d", 244},
                                            {"c3d/c3d.org/sample32/vicon_zerowire.c3d", 306},
                                            {"c3d/ezc3d/Qualisys.c3d", 705},
                                            {"c3d/btk/PiG_Motion-FlatFoot-Full.c3d", 148},
                                            {"c3d/btk/FunctionalWalk.c3d", 480}};
  for (const auto& [file, frame] : first) {
    const Recording r = readData(file);
    EXPECT_EQ(r.first_frame, frame) << file;
    EXPECT_DOUBLE_EQ(r.timeOfRow(0), (frame - 1) / r.rate()) << file;
  }
}

TEST(C3dReader, FunctionalWalkFlatEventTimes) {
  // TIMES stored flat (22 values for 11 events): still minutes + seconds pairs.
  const Recording r = readData("c3d/btk/FunctionalWalk.c3d");
  ASSERT_EQ(r.events.size(), 11u);
  EXPECT_EQ(r.events[0].label, "Foot Strike");
  EXPECT_EQ(r.events[0].context, "Left");
  EXPECT_NEAR(r.events[0].time_s, 5.05, 1e-6);
  EXPECT_NEAR(r.events[10].time_s, 5.158333, 1e-5);
}

TEST(C3dReader, GapsStoredAsZeroWithInvalidWordAreMissing) {
  // sample23 writes gaps as (0,0,0) with word 4 = 65535.0 (0xFFFF = -1 as int16): 26851 samples.
  const Recording r = readData("c3d/c3d.org/sample23/Vicon_analysis.c3d");
  EXPECT_EQ(missingCount(r), 26851);
  for (int f = 0; f < r.frameCount(); ++f)
    for (int m = 0; m < r.markers.markerCount(); ++m)
      if (!r.markers.isMissing(f, m)) {
        ASSERT_GT(r.markers.position(f, m).norm(), 0.0);
      }
}

TEST(C3dReader, ZeroSamplesWithEmptyWord4AreMissingAndCounted) {
  const Recording r = readData("c3d/c3d.org/sample03/gait-pig.c3d");
  EXPECT_TRUE(hasWarningContaining(r, "583 samples stored as (0,0,0)"));
}

TEST(C3dReader, DuplicateLabelsKeptDistinct) {
  const Recording r = readData("c3d/btk/Gait.c3d");
  EXPECT_NE(r.markers.indexOf("RKNE"), -1);
  EXPECT_NE(r.markers.indexOf("RKNE_2"), -1);
  EXPECT_TRUE(hasWarningContaining(r, "RKNE -> RKNE_2"));
  std::vector<std::string> sorted = r.markers.labels;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
}

TEST(C3dReader, MissingPointParametersFallBackToHeader) {
  const Recording r = readData("c3d/c3d.org/sample28/dynamic.C3D");
  EXPECT_DOUBLE_EQ(r.rate(), 100.0);
  EXPECT_EQ(r.storage, "float");
  EXPECT_EQ(r.frameCount(), 296);
  EXPECT_TRUE(hasWarningContaining(r, "POINT:RATE missing"));
  EXPECT_TRUE(hasWarningContaining(r, "POINT:UNITS"));
}

TEST(C3dReader, TruncatedOptotrakKeepsFramesPresent) {
  const Recording r = readData("c3d/ezc3d/Optotrak.c3d");
  EXPECT_EQ(r.frameCount(), 29);
  EXPECT_EQ(r.markers.markerCount(), 54);
  EXPECT_TRUE(hasWarningContaining(r, "1149 frames declared, 29 complete frames present"));
  EXPECT_NEAR(r.markers.position(0, 0).x() * 1000.0, 326.3138, 0.001);
}

TEST(C3dReader, AlbertoRealIsInt16Storage) {
  // Named REAL, stored int16: read as int16 it agrees with AlbertoINT (same trial, scale 0.3076 mm)
  // on every label the two files share.
  const Recording real = readData("c3d/c3d.org/sample34/AlbertoREAL.c3d");
  const Recording integer = readData("c3d/c3d.org/sample34/AlbertoINT.c3d");
  EXPECT_EQ(real.storage, "int");
  EXPECT_EQ(real.frameCount(), 4921);
  EXPECT_EQ(missingCount(real), 0);
  int shared = 0;
  double worst = 0;
  for (int m = 0; m < integer.markers.markerCount(); ++m) {
    const int j = real.markers.indexOf(integer.markers.labels[m]);
    if (j < 0) continue;
    ++shared;
    for (int f = 0; f < integer.frameCount(); ++f)
      worst = std::max(worst, (integer.markers.position(f, m) - real.markers.position(f, j)).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(shared, 40);
  EXPECT_LT(worst, 0.3077e-3 + 0.001e-3);
}

TEST(C3dReader, DamagedParameterSectionsRecoverWithWarnings) {
  const Recording bad_offset = readData("c3d/btk/badParameterOffset.c3d");
  EXPECT_EQ(bad_offset.markers.markerCount(), 41);
  EXPECT_EQ(bad_offset.markers.labels[0], "Point    1");
  EXPECT_EQ(bad_offset.units, "mm");
  EXPECT_TRUE(hasWarningContaining(bad_offset, "offset-to-next"));
  const Recording bad_section = readData("c3d/c3d.org/sample18/bad_parameter_section.c3d");
  EXPECT_EQ(bad_section.frameCount(), 332);
  EXPECT_TRUE(hasWarningContaining(bad_section, "malformed"));
  const Recording overflow = readData("c3d/btk/parameterOverflow.c3d");
  EXPECT_EQ(overflow.processor, "dec");
  EXPECT_TRUE(hasWarningContaining(overflow, "beyond the 23552 bytes its header declares"));
  EXPECT_EQ(overflow.events.size(), 6u);
}

TEST(C3dReader, EmptyFileIsAClearError) {
  try {
    readData("c3d/btk/Empty.c3d");
    FAIL() << "expected ReadError";
  } catch (const ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("Empty.c3d"), std::string::npos);
    EXPECT_NE(e.reason().find("empty"), std::string::npos);
  }
  EXPECT_THROW(C3dReader::read(dataPath("c3d/does-not-exist.c3d")), ReadError);
  try {
    C3dReader::read(dataPath("c3d"));
    FAIL() << "expected ReadError for a directory";
  } catch (const ReadError& e) {
    EXPECT_EQ(e.reason(), "is a directory, expected a regular file");
  }
}

// Every C3D file in data/ and what reading it gives.
TEST(C3dReader, EveryBundledFileReadsOrFailsCleanly) {
  struct Expect {
    int frames;  // -1: ReadError
    int points;
    int first;
    const char* processor;
    const char* storage;
  };
  const std::map<std::string, Expect> expected = {
      {"c3d/btk/561xxa01_anonym.C3D", {361, 34, 1, "intel", "float"}},
      {"c3d/btk/Empty.c3d", {-1, 0, 0, "", ""}},
      {"c3d/btk/FunctionalWalk.c3d", {438, 146, 480, "intel", "float"}},
      {"c3d/btk/Gait.c3d", {487, 33, 1, "dec", "int"}},
      {"c3d/btk/PiG_Motion-FlatFoot-Full.c3d", {315, 193, 148, "intel", "float"}},
      {"c3d/btk/badParameterOffset.c3d", {111, 41, 1, "intel", "float"}},
      {"c3d/btk/parameterOverflow.c3d", {101, 142, 1, "dec", "float"}},
      {"c3d/c3d.org/sample00_MotionAnalysisCorporation/Walk1.c3d", {151, 49, 1, "intel", "float"}},
      {"c3d/c3d.org/sample00_Vicon/pyCGM2_lower_limb_CGM24_Walking01.c3d", {493, 171, 63, "intel", "float"}},
      {"c3d/c3d.org/sample01/Eb015pi.c3d", {450, 26, 1, "intel", "int"}},
      {"c3d/c3d.org/sample01/Eb015pr.c3d", {450, 26, 1, "intel", "float"}},
      {"c3d/c3d.org/sample01/Eb015si.c3d", {450, 26, 1, "mips", "int"}},
      {"c3d/c3d.org/sample01/Eb015sr.c3d", {450, 26, 1, "mips", "float"}},
      {"c3d/c3d.org/sample01/Eb015vi.c3d", {450, 26, 1, "dec", "int"}},
      {"c3d/c3d.org/sample01/Eb015vr.c3d", {450, 26, 1, "dec", "float"}},
      {"c3d/c3d.org/sample02/dec_int.c3d", {89, 36, 1, "dec", "int"}},
      {"c3d/c3d.org/sample02/dec_real.c3d", {89, 36, 1, "dec", "float"}},
      {"c3d/c3d.org/sample02/pc_int.c3d", {89, 36, 1, "intel", "int"}},
      {"c3d/c3d.org/sample02/pc_real.c3d", {89, 36, 1, "intel", "float"}},
      {"c3d/c3d.org/sample02/sgi_int.c3d", {89, 36, 1, "mips", "int"}},
      {"c3d/c3d.org/sample02/sgi_real.c3d", {89, 36, 1, "mips", "float"}},
      {"c3d/c3d.org/sample03/gait-pig-nz.c3d", {301, 85, 300, "intel", "float"}},
      {"c3d/c3d.org/sample03/gait-pig.c3d", {142, 77, 1, "dec", "int"}},
      {"c3d/c3d.org/sample03/gait-raw.c3d", {142, 27, 1, "dec", "int"}},
      {"c3d/c3d.org/sample06/MACsample.c3d", {180, 33, 1, "mips", "int"}},
      {"c3d/c3d.org/sample06/newwalk.c3d", {360, 25, 1, "dec", "int"}},
      {"c3d/c3d.org/sample08/TESTAPI.c3d", {450, 26, 1, "intel", "int"}},
      {"c3d/c3d.org/sample08/TESTBPI.c3d", {450, 26, 1, "intel", "int"}},
      {"c3d/c3d.org/sample08/TESTCPI.c3d", {450, 26, 1, "intel", "int"}},
      {"c3d/c3d.org/sample08/TESTDPI.c3d", {450, 26, 1, "intel", "int"}},
      {"c3d/c3d.org/sample11/evart.c3d", {243, 22, 1, "dec", "int"}},
      {"c3d/c3d.org/sample18/bad_parameter_section.c3d", {332, 45, 1, "intel", "int"}},
      {"c3d/c3d.org/sample23/Vicon_analysis.c3d", {694, 89, 1, "intel", "float"}},
      {"c3d/c3d.org/sample26/Capture0002.c3d", {661, 18, 244, "intel", "float"}},
      {"c3d/c3d.org/sample28/dynamic.C3D", {296, 34, 1, "intel", "float"}},
      {"c3d/c3d.org/sample28/type1.C3D", {296, 28, 1, "intel", "float"}},
      {"c3d/c3d.org/sample32/vicon_zerowire.c3d", {306, 55, 306, "intel", "float"}},
      {"c3d/c3d.org/sample34/AlbertoINT.c3d", {4921, 40, 1, "intel", "int"}},
      {"c3d/c3d.org/sample34/AlbertoREAL.c3d", {4921, 64, 1, "intel", "int"}},
      {"c3d/ezc3d/Optotrak.c3d", {29, 54, 1, "intel", "float"}},
      {"c3d/ezc3d/Qualisys.c3d", {340, 55, 705, "intel", "float"}},
      {"c3d/opensim/walking2.c3d", {1249, 44, 1, "intel", "float"}},
  };
  int seen = 0;
  namespace fs = std::filesystem;
  for (const auto& entry : fs::recursive_directory_iterator(ASPACE_DATA_DIR)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (!entry.is_regular_file() || ext != ".c3d") continue;
    const std::string rel = fs::relative(entry.path(), ASPACE_DATA_DIR).generic_string();
    auto it = expected.find(rel);
    ASSERT_NE(it, expected.end()) << "no expectation for " << rel;
    ++seen;
    const Expect& e = it->second;
    if (e.frames < 0) {
      EXPECT_THROW(C3dReader::read(entry.path().string()), ReadError) << rel;
      continue;
    }
    const Recording r = C3dReader::read(entry.path().string());
    EXPECT_EQ(r.frameCount(), e.frames) << rel;
    EXPECT_EQ(r.markers.markerCount(), e.points) << rel;
    EXPECT_EQ(r.first_frame, e.first) << rel;
    EXPECT_EQ(r.processor, e.processor) << rel;
    EXPECT_EQ(r.storage, e.storage) << rel;
    EXPECT_GT(r.rate(), 0.0) << rel;
    // Valid samples are finite, missing ones NaN: never a silent zero or garbage.
    for (int f = 0; f < r.frameCount(); ++f)
      for (int m = 0; m < r.markers.markerCount(); ++m) {
        const Eigen::Vector3d p = r.markers.position(f, m);
        if (r.markers.isMissing(f, m)) {
          ASSERT_TRUE(p.array().isNaN().all()) << rel;
        } else {
          ASSERT_TRUE(p.allFinite() && p.cwiseAbs().maxCoeff() < 100.0) << rel << " frame " << f << " marker " << m;
        }
      }
  }
  EXPECT_EQ(seen, static_cast<int>(expected.size()));
}
}  // namespace ASPACE_TEST_FILE
