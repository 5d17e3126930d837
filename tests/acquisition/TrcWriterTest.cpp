// TrcWriter read back by the project's TrcReader: every sample exactly (float precision, the
// wire's), missing samples blank, the frame numbers and times, and the turn to OpenSim's Y-up frame.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aspace/acquisition/TrcReader.h"
#include "aspace/acquisition/TrcWriter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;

namespace {

// Positions stored as the exporters hold them: floats widened to double.
Recording floats(Recording r) {
  for (int f = 0; f < r.frameCount(); ++f)
    for (int c = 0; c < r.markers.positions.cols(); ++c)
      if (!std::isnan(r.markers.positions(f, c))) r.markers.positions(f, c) = static_cast<float>(r.markers.positions(f, c));
  return r;
}

void expectSame(const Recording& written, const Recording& back, const TrcWriter::Rotation& turn) {
  ASSERT_EQ(back.frameCount(), written.frameCount());
  ASSERT_EQ(back.markers.markerCount(), written.markers.markerCount());
  EXPECT_EQ(back.first_frame, written.first_frame);
  EXPECT_EQ(back.rate(), written.rate());
  EXPECT_EQ(back.units, "m");
  for (int f = 0; f < written.frameCount(); ++f) {
    EXPECT_NEAR(back.timeOfRow(f), written.timeOfRow(f), 1e-12);
    for (int m = 0; m < written.markers.markerCount(); ++m) {
      ASSERT_EQ(back.markers.isMissing(f, m), written.markers.isMissing(f, m)) << f << " " << m;
      if (written.markers.isMissing(f, m)) continue;
      for (int a = 0; a < 3; ++a)
        ASSERT_EQ(static_cast<float>(back.markers.positions(f, 3 * m + a)),
                  static_cast<float>(turn.sign[a] * written.markers.positions(f, 3 * m + turn.index[a])))
            << f << " " << m << " axis " << a;
    }
  }
}

}  // namespace

TEST(TrcWriter, RealFileReadsBackSampleForSample) {
  const Recording original = floats(TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  Recording r = original;
  r.declared_up_axis = 'y';  // OpenSim's own frame: written unchanged
  const Recording back = TrcReader::parse(TrcWriter::encode(r, "subject01_walk1.trc"), "back.trc");
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  EXPECT_EQ(back.markers.labels, original.markers.labels);
  expectSame(r, back, {});
}

TEST(TrcWriter, ZUpAndXUpAreTurnedToYUpByAProperRotation) {
  Recording r;
  r.file = "lab";
  r.first_frame = 10;
  r.markers.rate_hz = 30;
  r.markers.labels = {"RHEE", "head\ttop", "line\nbreak"};
  r.markers.resize(4, 3);
  for (int f = 0; f < 4; ++f)
    for (int m = 0; m < 3; ++m)
      if (f != 2 || m != 1) r.markers.setPosition(f, m, Eigen::Vector3d(0.1f * f + m, -0.25f * m, 1.5f + 0.01f * f));
  r = floats(r);
  for (char up : {'z', 'x'}) {
    r.declared_up_axis = up;
    const auto turn = TrcWriter::toYUp(up);
    // A proper rotation: a permutation with one sign flipped when the permutation is odd.
    EXPECT_EQ(turn.index[1], up == 'z' ? 2 : 0) << "OpenSim's Y is the recording's up axis";
    const Recording back = TrcReader::parse(TrcWriter::encode(r, "lab.trc"), "back.trc");
    EXPECT_EQ(back.markers.labels, (std::vector<std::string>{"RHEE", "head_top", "line_break"}));
    expectSame(r, back, turn);
    // OpenSim's Y is the height: marker 0's z (1.5 m) when Z was up, its x when X was.
    EXPECT_EQ(back.markers.positions(0, 1), r.markers.positions(0, up == 'z' ? 2 : 0));
  }
}
}  // namespace ASPACE_TEST_FILE
