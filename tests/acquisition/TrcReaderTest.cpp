// TrcReader on the real TRC files in data/trc: golden values copied from the files, and errors on
// corrupted copies of them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"
#include "aspace/acquisition/TrcReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::acquisition::ReadError;
using aspace::acquisition::Recording;
using aspace::acquisition::TrcReader;
using ::testing::HasSubstr;

namespace {
const std::string kTrc = std::string(ASPACE_DATA_DIR) + "/trc/";

std::string errorOf(const std::string& text, const std::string& name = "bad.trc") {
  try {
    TrcReader::parse(text, name);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "no error";
}

std::string subjectText() { return aspace::acquisition::readTextFile(kTrc + "opensim/subject01_walk1.trc"); }

/// Replaces the first occurrence of `from` in `text`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}
}  // namespace

TEST(TrcReader, Subject01Walk1Golden) {
  const Recording r = TrcReader::read(kTrc + "opensim/subject01_walk1.trc");
  EXPECT_EQ(r.format, "trc");
  EXPECT_EQ(r.units, "mm");
  EXPECT_EQ(r.rate(), 60.0);
  EXPECT_EQ(r.frameCount(), 151);
  EXPECT_EQ(r.markers.markerCount(), 41);
  EXPECT_EQ(r.first_frame, 1);
  EXPECT_EQ(r.declared_up_axis, 0);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.markers.labels.front(), "R.ASIS");
  EXPECT_EQ(r.markers.labels.back(), "Top.Head");
  // Row 1: R.ASIS 617.247620 1055.275020 170.781980 mm.
  const Eigen::Vector3d first = r.markers.position(0, 0);
  EXPECT_DOUBLE_EQ(first.x(), 0.617247620);
  EXPECT_DOUBLE_EQ(first.y(), 1.055275020);
  EXPECT_DOUBLE_EQ(first.z(), 0.170781980);
  // Row 151 (time 2.5 s): Top.Head 614.139710 1776.270510 23.298670 mm.
  const Eigen::Vector3d last = r.markers.position(150, 40);
  EXPECT_DOUBLE_EQ(last.x(), 0.614139710);
  EXPECT_DOUBLE_EQ(last.y(), 1.776270510);
  EXPECT_DOUBLE_EQ(last.z(), 0.023298670);
  EXPECT_EQ((r.markers.missing != 0).count(), 0);
  EXPECT_DOUBLE_EQ(r.timeOfRow(150), 2.5);
}

TEST(TrcReader, BlanksAreMissingNeverZero) {
  const Recording r = TrcReader::read(kTrc + "opensim/dataWithBlanksForMissingMarkers.trc");
  EXPECT_EQ(r.rate(), 250.0);
  EXPECT_EQ(r.frameCount(), 464);
  EXPECT_EQ(r.markers.markerCount(), 40);
  EXPECT_EQ(r.markers.labels[0], "LTH3");
  // LTH3 is blank up to frame 57 and first seen at frame 58: 4302.32861 491.92059 671.67871.
  for (int f = 0; f < 57; ++f) {
    EXPECT_TRUE(r.markers.isMissing(f, 0)) << f;
    EXPECT_TRUE(std::isnan(r.markers.positions(f, 0)));
  }
  ASSERT_FALSE(r.markers.isMissing(57, 0));
  EXPECT_DOUBLE_EQ(r.markers.position(57, 0).x(), 4.30232861);
  EXPECT_DOUBLE_EQ(r.markers.position(57, 0).y(), 0.49192059);
  EXPECT_DOUBLE_EQ(r.markers.position(57, 0).z(), 0.67167871);
  // SOURCES.md: 80.8% of coordinate cells blank.
  const double missingShare = double((r.markers.missing != 0).count()) / r.markers.missing.size();
  EXPECT_NEAR(missingShare, 0.808, 0.001);
  for (int f = 0; f < r.frameCount(); ++f)
    for (int m = 0; m < r.markers.markerCount(); ++m)
      if (!r.markers.isMissing(f, m)) {
        EXPECT_FALSE(std::isnan(r.markers.positions(f, 3 * m)));
      }
}

TEST(TrcReader, HeaderFrameCountDisagreeingWithRowsIsAWarning) {
  const Recording r = TrcReader::read(kTrc + "opensim/walk_free_01.trc");
  EXPECT_EQ(r.frameCount(), 73);
  EXPECT_EQ(r.first_frame, 185);
  EXPECT_NEAR(r.timeOfRow(0), 3.067, 1e-3);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("NumFrames 900"));
  EXPECT_THAT(r.warnings[0], HasSubstr("73 data rows"));
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).x(), 0.596881230);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).z(), 0.118560020);
}

TEST(TrcReader, PaddedHeaderValues) {
  // motion_capture_walk.trc pads header values with double tabs.
  const Recording r = TrcReader::read(kTrc + "opensim/motion_capture_walk.trc");
  EXPECT_EQ(r.rate(), 100.0);
  EXPECT_EQ(r.frameCount(), 238);
  EXPECT_EQ(r.markers.markerCount(), 41);
  EXPECT_EQ(r.markers.labels[0], "R.Shoulder");
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).x(), -0.652630);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).y(), 1.529542);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).z(), -0.094520);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(TrcReader, BtkGaitLabelCountBelowHeaderCount) {
  const Recording r = TrcReader::read(kTrc + "btk/Gait.trc");
  EXPECT_EQ(r.rate(), 100.0);
  EXPECT_EQ(r.frameCount(), 487);
  EXPECT_EQ(r.markers.markerCount(), 33);
  EXPECT_EQ(r.markers.labels[22], "R.Knee.Medial");
  EXPECT_EQ(r.markers.labels[32], "PX");
  ASSERT_GE(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("NumMarkers 66 but 33 marker labels"));
  EXPECT_GT((r.markers.missing != 0).count(), 0);
}

TEST(TrcReader, MetresUnitsAreNotScaled) {
  const std::string text = replaced(subjectText(), "\tmm\t", "\tm\t");
  const Recording r = TrcReader::parse(text, "m.trc");
  EXPECT_EQ(r.units, "m");
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).x(), 617.247620);
}

TEST(TrcReader, Errors) {
  EXPECT_THAT(errorOf(""), HasSubstr("bad.trc: empty file"));
  EXPECT_THAT(errorOf("hello\nworld\n"), HasSubstr("bad.trc: line 1: expected a TRC header starting with PathFileType"));
  const std::string full = subjectText();
  EXPECT_THAT(errorOf(full.substr(0, full.find("Frame#"))), HasSubstr("truncated header"));
  const std::string headerOnly = full.substr(0, full.find("\n1\t0.000000"));
  EXPECT_THAT(errorOf(headerOnly), HasSubstr("no data rows"));
  EXPECT_THAT(errorOf(replaced(full, "617.247620", "6x7.2")),
              HasSubstr("bad.trc: line 7: expected a number for a coordinate of R.ASIS, found \"6x7.2\""));
  EXPECT_THAT(errorOf(replaced(full, "\tmm\t", "\tfurlong\t")), HasSubstr("unsupported Units \"furlong\""));
  EXPECT_THAT(errorOf(replaced(full, "60.00\t60.00", "abc\t60.00")),
              HasSubstr("line 3: expected a number for DataRate, found \"abc\""));
  EXPECT_THAT(errorOf(replaced(full, "60.00\t60.00", "0\t60.00")), HasSubstr("positive DataRate"));
  EXPECT_THAT(errorOf(replaced(full, "Frame#", "Frames")), HasSubstr("line 4: expected the label line"));
  EXPECT_THAT(errorOf(replaced(full, "\n1\t0.000000", "\none\t0.000000")), HasSubstr("line 7: expected an integer for Frame#"));
  EXPECT_THAT(errorOf(replaced(full, "\tmm\t60.00\t1\t       151", "\tmm")), HasSubstr("expected 8 header values"));
}

TEST(TrcReader, HugeHeaderFrameCountDoesNotAllocate) {
  const std::string text = replaced(subjectText(), "       151\t41", "1000000000000\t41");
  const Recording r = TrcReader::parse(text, "huge.trc");
  EXPECT_EQ(r.frameCount(), 151);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("NumFrames 1000000000000"));
}

TEST(TrcReader, MissingFileNamesTheFile) {
  try {
    TrcReader::read("/nonexistent/x.trc");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.trc");
    EXPECT_THAT(e.what(), HasSubstr("no such file"));
  }
}

TEST(TrcReader, ShortRowsCannotInflateStorage) {
  // 2000 labels but rows holding only Frame# and Time: 2000 x 1000 samples from ~20 kB of text.
  std::string text = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tUnits\n60\tmm\nFrame#\tTime";
  for (int m = 0; m < 2000; ++m) text += "\tM" + std::to_string(m) + "\t\t";
  text += "\n\tX1\n";
  for (int f = 1; f <= 1000; ++f) text += std::to_string(f) + "\t0\n";
  EXPECT_THAT(errorOf(text, "short.trc"), HasSubstr("short.trc: 1000 frames x 2000 markers is more samples than"));
  // The same rows with 10 labels are fine: short rows are missing samples.
  std::string small = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tUnits\n60\tmm\nFrame#\tTime";
  for (int m = 0; m < 10; ++m) small += "\tM" + std::to_string(m) + "\t\t";
  small += "\n\tX1\n1\t0\n2\t0.0166\t1\t2\t3\n";
  const Recording r = TrcReader::parse(small, "small.trc");
  EXPECT_EQ(r.frameCount(), 2);
  EXPECT_TRUE(r.markers.isMissing(0, 0));
  EXPECT_FALSE(r.markers.isMissing(1, 0));
  EXPECT_DOUBLE_EQ(r.markers.position(1, 0).z(), 0.003);
  EXPECT_TRUE(r.markers.isMissing(1, 1));
}
}  // namespace ASPACE_TEST_FILE
