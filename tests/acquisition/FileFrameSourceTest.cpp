// FileFrameSource on real TRC recordings: output frame counts, exact copies where the 30 Hz grid
// meets a source row, linear interpolation between rows elsewhere, missing propagation, and the
// MarkerFrame it fills.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::acquisition::FileFrameSource;
using aspace::acquisition::TrcReader;

namespace {
const std::string kTrc = std::string(ASPACE_DATA_DIR) + "/trc/";
}

TEST(FileFrameSource, Subject01At60HzTakesEveryOtherRow) {
  const auto recording = TrcReader::read(kTrc + "opensim/subject01_walk1.trc");
  const FileFrameSource source(recording, 30.0);
  // 151 rows at 60 Hz span 2.5 s: 2.5 * 30 + 1 = 76 frames.
  ASSERT_EQ(source.framesPerPass(), 76);
  EXPECT_EQ(source.rate(), 30.0);
  const auto& out = source.resampled();
  // Frame 1 = row 3 of the file (Frame# 3, t 0.033): R.ASIS 620.292240 1051.771240 165.859380 mm.
  EXPECT_DOUBLE_EQ(out.position(1, 0).x(), 0.620292240);
  EXPECT_DOUBLE_EQ(out.position(1, 0).y(), 1.051771240);
  EXPECT_DOUBLE_EQ(out.position(1, 0).z(), 0.165859380);
  // Frame 75 = row 151 (t 2.5 s): Top.Head 614.139710 1776.270510 mm.
  EXPECT_DOUBLE_EQ(out.position(75, 40).x(), 0.614139710);
  EXPECT_DOUBLE_EQ(out.position(75, 40).y(), 1.776270510);

  aspace::proto::MarkerFrame frame;
  source.fill(75, 2, frame);
  EXPECT_EQ(frame.frame(), 75u);
  EXPECT_EQ(frame.pass(), 2u);
  EXPECT_EQ(frame.source_frame(), 151);
  EXPECT_DOUBLE_EQ(frame.time_s(), 2.5);
  ASSERT_EQ(frame.xyz_size(), 3 * 41);
  ASSERT_EQ(frame.missing_size(), 41);
  EXPECT_FLOAT_EQ(frame.xyz(3 * 40), 0.614139710f);
  EXPECT_FALSE(frame.missing(40));

  const auto info = source.sessionInfo("walk", true);
  EXPECT_EQ(info.session(), "walk");
  EXPECT_EQ(info.labels_size(), 41);
  EXPECT_EQ(info.labels(0), "R.ASIS");
  EXPECT_EQ(info.units(), "m");
  EXPECT_EQ(info.rate_hz(), 30.0);
  EXPECT_EQ(info.source_rate_hz(), 60.0);
  EXPECT_EQ(info.frame_count(), 76u);
  EXPECT_TRUE(info.looping());
  EXPECT_EQ(info.source(), aspace::proto::SOURCE_FILE);
}

TEST(FileFrameSource, MotionCaptureWalkAt100HzInterpolates) {
  const auto recording = TrcReader::read(kTrc + "opensim/motion_capture_walk.trc");
  const FileFrameSource source(recording, 30.0);
  // 238 rows at 100 Hz span 2.37 s: floor(71.1) + 1 = 72 frames.
  ASSERT_EQ(source.framesPerPass(), 72);
  // Frame 1 lies at t = 1/30 s, a third of the way from Frame# 4 to Frame# 5: Catmull-Rom with
  // tangents from Frame# 3 and Frame# 6 (x: -629.317, -617.499, -605.851, -594.025 mm), Hermite
  // weights at s = 1/3: h00 = 20/27, h10 = 4/27, h01 = 7/27, h11 = -2/27.
  auto catmullRom = [](double p0, double p1, double p2, double p3) {
    return (20.0 * p1 + 4.0 * (p2 - p0) / 2.0 + 7.0 * p2 - 2.0 * (p3 - p1) / 2.0) / 27.0 / 1000.0;
  };
  EXPECT_NEAR(source.resampled().position(1, 0).x(), catmullRom(-629.317, -617.499, -605.851, -594.025), 1e-12);
  EXPECT_NEAR(source.resampled().position(1, 0).y(), catmullRom(1532.562, 1533.806, 1534.710, 1535.373), 1e-12);
  // Frame 3 = Frame# 11 (t 0.1 s) exactly.
  EXPECT_EQ(source.resampled().position(3, 0), recording.markers.position(10, 0));
  aspace::proto::MarkerFrame frame;
  source.fill(1, 0, frame);
  EXPECT_EQ(frame.source_frame(), 4);  // nearest row: 3.33 -> row 3 = Frame# 4
  EXPECT_EQ(frame.residual(0), 0.0f);  // interpolated
  source.fill(71, 0, frame);
  EXPECT_NEAR(frame.time_s(), 71.0 / 30.0, 1e-12);
  EXPECT_EQ(frame.source_frame(), 238);
}

TEST(FileFrameSource, LongGapsStayMissingShortOnesAreBridged) {
  const auto recording = TrcReader::read(kTrc + "btk/Gait.trc");
  const FileFrameSource source(recording, 30.0);
  const auto& in = recording.markers;
  const auto& out = source.resampled();
  ASSERT_EQ(source.framesPerPass(), 146);  // 487 rows at 100 Hz = 4.86 s
  int inside_long_gap = 0, between_valid = 0;
  for (int k = 0; k < out.frameCount(); ++k) {
    const double u = k * 100.0 / 30.0;
    const int i = static_cast<int>(std::floor(u + 1e-9));
    if (i + 1 >= in.frameCount()) continue;
    for (int m = 0; m < in.markerCount(); ++m) {
      if (!in.isMissing(i, m) && !in.isMissing(i + 1, m)) {
        ++between_valid;
        EXPECT_FALSE(out.isMissing(k, m)) << "frame " << k << " " << in.labels[m];
        continue;
      }
      // Missing for 0.1 s or more on both sides of u: longer than the 0.1 s bridge, never invented.
      bool long_gap = i >= 10 && i + 11 < in.frameCount();
      for (int r = i - 10; long_gap && r <= i + 11; ++r) long_gap = in.isMissing(r, m);
      if (!long_gap) continue;
      ++inside_long_gap;
      EXPECT_TRUE(out.isMissing(k, m)) << "frame " << k << " " << in.labels[m];
      EXPECT_TRUE(std::isnan(out.position(k, m).x()));
      aspace::proto::MarkerFrame frame;
      source.fill(k, 0, frame);
      EXPECT_TRUE(frame.missing(m));
      EXPECT_TRUE(std::isnan(frame.xyz(3 * m)));
      EXPECT_EQ(frame.residual(m), -1.0f);
    }
  }
  EXPECT_GT(inside_long_gap, 100) << "Gait.trc is 45% blank: it has long gaps";
  EXPECT_GT(between_valid, 1000);
}

TEST(FileFrameSource, RejectsEmptyRecordingAndBadRate) {
  aspace::acquisition::Recording empty;
  empty.file = "empty.trc";
  empty.markers.rate_hz = 100.0;
  try {
    FileFrameSource source(empty, 30.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty.trc: nothing to replay (0 frames"), std::string::npos) << e.what();
  }
  const auto recording = TrcReader::read(kTrc + "opensim/subject01_walk1.trc");
  EXPECT_THROW(FileFrameSource(recording, 0.0), std::invalid_argument);
  EXPECT_THROW(FileFrameSource(recording, std::nan("")), std::invalid_argument);
}

namespace {
// Keeps what a FrameSource hands over, in order.
struct Collected : aspace::acquisition::FrameSink {
  std::vector<aspace::proto::SessionInfo> descriptors;
  std::vector<aspace::proto::MarkerFrame> frames;
  int states = 0;
  void onDescriptor(const aspace::proto::SessionInfo& d) override { descriptors.push_back(d); }
  void onFrame(aspace::proto::MarkerFrame& f) override { frames.push_back(f); }
  void onSourceState(aspace::proto::SourceState, const std::string&) override { ++states; }
};
}  // namespace

TEST(FileFrameSource, AsAFrameSourceDescribesThenYieldsEachFrameAndEndsWithTheLast) {
  using aspace::acquisition::FrameSource;
  const auto recording = TrcReader::read(kTrc + "opensim/subject01_walk1.trc");
  FileFrameSource source(recording, 30.0);
  EXPECT_EQ(source.timing(), FrameSource::Timing::Recorded);
  EXPECT_EQ(source.kind(), aspace::proto::SOURCE_FILE);
  EXPECT_EQ(source.name(), recording.file);
  Collected sink;
  EXPECT_EQ(source.pump(sink, 0), FrameSource::PumpResult::Delivered);
  ASSERT_EQ(sink.descriptors.size(), 1u);  // the descriptor alone first
  EXPECT_TRUE(sink.frames.empty());
  EXPECT_EQ(sink.descriptors[0].labels_size(), 41);
  EXPECT_EQ(sink.descriptors[0].frame_count(), 76u);
  EXPECT_FALSE(sink.descriptors[0].looping());
  int calls = 0;
  while (source.pump(sink, 0) == FrameSource::PumpResult::Delivered) ++calls;
  EXPECT_EQ(calls, 75);                  // 75 Delivered, then Ended together with frame 75
  ASSERT_EQ(sink.frames.size(), 76u);
  for (int k = 0; k < 76; ++k) {
    EXPECT_EQ(sink.frames[k].frame(), static_cast<unsigned>(k));
    EXPECT_EQ(sink.frames[k].capture_ns(), 0);  // no capture clock: the publisher stamps the release
  }
  EXPECT_FLOAT_EQ(sink.frames[75].xyz(3 * 40), 0.614139710f);  // Top.Head at 2.5 s, as fill() gives
  EXPECT_EQ(source.pump(sink, 0), FrameSource::PumpResult::Ended);
  EXPECT_EQ(sink.frames.size(), 76u);
  EXPECT_EQ(sink.states, 0);

  // Looping: pass 1 follows frame 75 of pass 0, until stop().
  FileFrameSource looping(recording, 30.0);
  looping.setLooping(true);
  Collected loop_sink;
  for (int i = 0; i < 1 + 76 + 3; ++i) EXPECT_EQ(looping.pump(loop_sink, 0), FrameSource::PumpResult::Delivered);
  EXPECT_TRUE(loop_sink.descriptors[0].looping());
  ASSERT_EQ(loop_sink.frames.size(), 79u);
  EXPECT_EQ(loop_sink.frames[76].frame(), 0u);
  EXPECT_EQ(loop_sink.frames[76].pass(), 1u);
  EXPECT_EQ(loop_sink.frames[78].frame(), 2u);
  looping.stop();
  EXPECT_EQ(looping.pump(loop_sink, 0), FrameSource::PumpResult::Ended);
}

TEST(FileFrameSource, RatesItCannotResampleAreRefusedNamingTheFile) {
  // Before: 0 resampled frames, then element 0 of an empty vector read (capture crashed).
  aspace::acquisition::Recording rec;
  rec.file = "slow.trc";
  rec.markers.labels = {"A"};
  rec.markers.resize(10, 1);
  for (int k = 0; k < 10; ++k) rec.markers.setPosition(k, 0, Eigen::Vector3d(k, 0, 0));
  for (double rate : {0.5, 1e-6, 2e5, 1e300}) {
    rec.markers.rate_hz = rate;
    try {
      aspace::acquisition::FileFrameSource source(rec, 30.0);
      ADD_FAILURE() << rate << " Hz accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("slow.trc: recording rate ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("outside 1 Hz - 100 kHz"), std::string::npos) << e.what();
    }
  }
  rec.markers.rate_hz = 100;
  EXPECT_THROW(aspace::acquisition::FileFrameSource(rec, 1e6), std::invalid_argument);
  EXPECT_NO_THROW(aspace::acquisition::FileFrameSource(rec, 30.0));
}
}  // namespace ASPACE_TEST_FILE
