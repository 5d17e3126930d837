// Golden-value tests of what C3dReader keeps besides the markers: model outputs stored as points
// (Vicon Plug-in Gait angles) in their own units, and the file's named parameters (PROCESSING,
// SEG, ...). Values checked against an independent reader (pyc3d) on the real files in data/.
#include <gtest/gtest.h>

#include <cmath>

#include "aspace/acquisition/C3dReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::acquisition::C3dReader;
using aspace::acquisition::Recording;

namespace {

Recording readData(const std::string& rel) { return C3dReader::read(std::string(ASPACE_DATA_DIR) + "/" + rel); }

Eigen::Vector3d quantity(const Recording& r, const std::string& label, int frame) {
  const int q = r.quantities.indexOf(label);
  EXPECT_GE(q, 0) << label;
  if (q < 0) return Eigen::Vector3d::Constant(NAN);
  return r.quantities.values.block<1, 3>(frame, 3 * q).transpose();
}

}  // namespace

// Angles are degrees stored as coordinates: POINT:UNITS (mm) must not scale them.
TEST(C3dModelOutputs, AnglesStayInDegreesInFloatFiles) {
  const Recording r = readData("c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
  const Eigen::Vector3d hip = quantity(r, "LHipAngles", 0);
  EXPECT_NEAR(hip.x(), -16.0329018, 1e-5);
  EXPECT_NEAR(hip.y(), 0.421752, 1e-5);
  EXPECT_NEAR(hip.z(), -13.5404501, 1e-5);
  const int q = r.quantities.indexOf("LHipAngles");
  EXPECT_EQ(r.quantities.kinds[q], "angle");
  EXPECT_EQ(r.quantities.units[q], "deg");
  // The same point among the markers is scaled like a coordinate (mm -> m), 1000 times smaller.
  const int m = r.markers.indexOf("LHipAngles");
  ASSERT_GE(m, 0);
  EXPECT_NEAR(r.markers.position(0, m).x() * 1000.0, hip.x(), 1e-9);
  // Forces, moments and powers are quantities too; the segment-axis points (LFEO...) are positions.
  EXPECT_GE(r.quantities.indexOf("LKneeMoment"), 0);
  EXPECT_EQ(r.quantities.units[r.quantities.indexOf("LKneeMoment")], "Nmm");
  EXPECT_EQ(r.quantities.indexOf("LFEO"), -1);
  EXPECT_EQ(r.quantities.indexOf("LASI"), -1);
  EXPECT_EQ(r.quantities.values.rows(), r.frameCount());
}

TEST(C3dModelOutputs, AnglesStayInDegreesInInt16FilesWithPrefixes) {
  const Recording r = readData("c3d/c3d.org/sample03/gait-pig.c3d");  // DEC int16, "A22:" prefixes
  const Eigen::Vector3d knee = quantity(r, "A22:LKneeAngles", 10);
  // int16 with POINT:SCALE 0.10916: the value is the stored integer times |SCALE|, in degrees.
  EXPECT_NEAR(knee.x(), 35.0410347, 1e-4);
  EXPECT_NEAR(knee.y(), 4.2573223, 1e-4);
  EXPECT_NEAR(knee.z(), -32.8577957, 1e-4);
}

TEST(C3dModelOutputs, FileWithoutModelOutputsHasNone) {
  const Recording r = readData("c3d/c3d.org/sample01/Eb015pi.c3d");
  EXPECT_EQ(r.quantities.count(), 0);
  EXPECT_EQ(r.quantities.values.cols(), 0);
}

TEST(C3dModelOutputs, NamedParametersAreExposed) {
  const Recording fw = readData("c3d/btk/FunctionalWalk.c3d");
  EXPECT_DOUBLE_EQ(*fw.number("PROCESSING", "LLegLength"), 885.0);
  EXPECT_DOUBLE_EQ(*fw.number("processing", "RKNEEWIDTH"), 99.0);
  EXPECT_NEAR(*fw.number("PROCESSING", "LSTATICPLANTFLEX"), 12.7087, 1e-4);
  EXPECT_DOUBLE_EQ(*fw.number("PROCESSING", "MARKER DIAMETER"), 14.0);  // Vicon Workstation's name, with a space
  EXPECT_FALSE(fw.number("PROCESSING", "NOSUCH").has_value());
  ASSERT_NE(fw.parameter("MANUFACTURER", "SOFTWARE"), nullptr);
  EXPECT_EQ(fw.parameter("MANUFACTURER", "SOFTWARE")->strings.at(0), "Vicon Workstation");
  EXPECT_FALSE(fw.number("MANUFACTURER", "SOFTWARE").has_value());  // text, not a number

  const Recording pig = readData("c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
  EXPECT_NEAR(*pig.number("PROCESSING", "RSTATICPLANTFLEX"), 0.16275457, 1e-7);  // Nexus: radians
  EXPECT_NEAR(*pig.number("PROCESSING", "INTERASISDISTANCE"), 199.902, 1e-3);

  const Recording nz = readData("c3d/c3d.org/sample03/gait-pig-nz.c3d");
  EXPECT_DOUBLE_EQ(*nz.number("SEG", "MARKER_DIAMETER"), 14.0);
  EXPECT_EQ(nz.parameter("PROCESSING", "LLEGLENGTH"), nullptr);
}
}  // namespace ASPACE_TEST_FILE
