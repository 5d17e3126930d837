// DeviceFrameSource: the shared transfer -> decoder -> message path, fed with the real walk
// (data/trc/opensim/subject01_walk1.trc) framed as a device sends it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "aspace/acquisition/DeviceFrameEncoder.h"
#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;
using ::testing::HasSubstr;

namespace {

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

struct Walk {
  Recording rec = TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
  FileFrameSource source{rec, 30.0};
  aspace::proto::SessionInfo info = source.sessionInfo("walk", false);
  aspace::proto::MarkerFrame frame(int k) const {
    aspace::proto::MarkerFrame f;
    source.fill(k, 0, f);
    return f;
  }
};

const Walk& walk() {
  static const Walk w;
  return w;
}

struct Recorder : FrameSink {
  void onSourceState(aspace::proto::SourceState, const std::string&) override {}  // DeviceFrameSource never calls it
  std::vector<aspace::proto::SessionInfo> descriptors;
  std::vector<aspace::proto::MarkerFrame> frames;
  void onDescriptor(const aspace::proto::SessionInfo& info) override { descriptors.push_back(info); }
  void onFrame(aspace::proto::MarkerFrame& frame) override { frames.push_back(frame); }
};

}  // namespace

TEST(DeviceFrameSource, RealWalkArrivesIntactAndStamped) {
  const Walk& w = walk();
  std::string stream;
  DeviceFrameEncoder::appendDescriptor(w.info, stream);
  for (int k = 0; k < w.source.framesPerPass(); ++k) DeviceFrameEncoder::appendFrame(1000 + k, w.frame(k), stream);
  Recorder rec;
  DeviceFrameSource source(rec);
  // 64-byte chunks, each "completing" 1 ms after the previous one.
  for (std::size_t at = 0, i = 0; at < stream.size(); at += 64, ++i)
    source.consume(bytes(stream).subspan(at, std::min<std::size_t>(64, stream.size() - at)), 5'000'000 + 1'000'000 * i);
  ASSERT_EQ(rec.descriptors.size(), 1u);
  EXPECT_EQ(rec.descriptors[0].labels_size(), 41);
  EXPECT_EQ(rec.descriptors[0].labels(0), w.info.labels(0));
  EXPECT_EQ(rec.descriptors[0].source(), aspace::proto::SOURCE_DEVICE);
  ASSERT_EQ(rec.frames.size(), 76u);
  for (int k = 0; k < 76; ++k) {
    const auto expected = w.frame(k);
    ASSERT_EQ(rec.frames[k].xyz_size(), 123);
    for (int i = 0; i < 123; ++i) {
      if (std::isnan(expected.xyz(i))) ASSERT_TRUE(std::isnan(rec.frames[k].xyz(i)));
      else ASSERT_EQ(rec.frames[k].xyz(i), expected.xyz(i)) << k << " " << i;
    }
    EXPECT_EQ(rec.frames[k].source_frame(), 1000 + k);
    EXPECT_EQ(rec.frames[k].time_s(), expected.time_s());
    // Stamped with the completion time of the chunk that completed the message.
    EXPECT_EQ(rec.frames[k].capture_ns(), rec.frames[k].latency().capture_ns());
    EXPECT_GE(rec.frames[k].capture_ns(), 5'000'000);
  }
  // Golden: the first frame of subject01_walk1 at 30 Hz is file row 0; its first marker in metres.
  EXPECT_FLOAT_EQ(rec.frames[0].xyz(0), static_cast<float>(w.rec.markers.positions(0, 0)));
  // The last message's final byte is in the last chunk.
  EXPECT_EQ(rec.frames.back().capture_ns(), 5'000'000 + 1'000'000 * ((stream.size() - 1) / 64));
  EXPECT_EQ(source.counters().gaps, 0u);
  EXPECT_EQ(source.counters().invalid, 0u);
}

TEST(DeviceFrameSource, CountsCounterGapsAndResets) {
  const Walk& w = walk();
  std::string stream;
  DeviceFrameEncoder::appendDescriptor(w.info, stream);
  for (std::uint32_t c : {10u, 11u, 14u, 15u, 20u, 3u, 4u}) DeviceFrameEncoder::appendFrame(c, w.frame(0), stream);
  // The 32-bit counter wraps: 0xFFFFFFFF -> 0 is in order.
  DeviceFrameEncoder::appendFrame(0xFFFFFFFFu, w.frame(0), stream);
  DeviceFrameEncoder::appendFrame(0u, w.frame(0), stream);
  Recorder rec;
  DeviceFrameSource source(rec);
  source.consume(bytes(stream), 1);
  EXPECT_EQ(rec.frames.size(), 9u);
  EXPECT_EQ(source.counters().gaps, 2u);         // 11->14, 15->20
  EXPECT_EQ(source.counters().frames_lost, 2u + 4u);
  // 20 -> 3 goes backwards; 4 -> 0xFFFFFFFF is "behind" by 6 modulo 2^32: both new baselines.
  EXPECT_EQ(source.counters().counter_resets, 2u);
}

TEST(DeviceFrameSource, RejectsFramesThatDisagreeWithTheDescriptor) {
  const Walk& w = walk();
  Recorder rec;
  DeviceFrameSource source(rec);
  std::string stream;
  DeviceFrameEncoder::appendFrame(0, w.frame(0), stream);  // before any descriptor
  source.consume(bytes(stream), 1);
  EXPECT_EQ(source.counters().before_descriptor, 1u);
  EXPECT_THAT(source.lastError(), HasSubstr("before any descriptor"));

  stream.clear();
  DeviceFrameEncoder::appendDescriptor(w.info, stream);
  auto short_frame = w.frame(1);
  short_frame.mutable_xyz()->Truncate(12);
  DeviceFrameEncoder::appendFrame(1, short_frame, stream);
  auto bad_flags = w.frame(2);
  bad_flags.mutable_missing()->Truncate(3);
  DeviceFrameEncoder::appendFrame(2, bad_flags, stream);
  const std::string not_proto = "\xff\xff\xff\xff\xff";
  DeviceFrameEncoder::append(DeviceMessageType::Frame, 3, bytes(not_proto), stream);
  source.consume(bytes(stream), 2);
  EXPECT_EQ(rec.descriptors.size(), 1u);
  EXPECT_EQ(rec.frames.size(), 0u);
  EXPECT_EQ(source.counters().invalid, 3u);
  EXPECT_EQ(source.lastError(), "frame 3: payload is not a serialised aspace.proto.MarkerFrame");

  // A descriptor without labels or with a bad rate is refused; the previous one stays in force.
  stream.clear();
  aspace::proto::SessionInfo bad = w.info;
  bad.set_rate_hz(-30);
  DeviceFrameEncoder::appendDescriptor(bad, stream);
  source.consume(bytes(stream), 3);
  EXPECT_THAT(source.lastError(), HasSubstr("expected a positive frame rate"));
  EXPECT_EQ(source.descriptor().rate_hz(), 30.0);
}

TEST(DeviceFrameSource, MissingFlagsAndNaNAgree) {
  const Walk& w = walk();
  auto f = w.frame(5);
  f.clear_missing();
  f.clear_residual();
  f.set_xyz(3 * 7 + 1, std::nanf(""));  // marker 7 lost by the device: only one coordinate NaN
  auto g = w.frame(6);
  g.set_missing(2, true);  // flagged but with numbers: the numbers must not survive
  std::string stream;
  DeviceFrameEncoder::appendDescriptor(w.info, stream);
  DeviceFrameEncoder::appendFrame(0, f, stream);
  DeviceFrameEncoder::appendFrame(1, g, stream);
  Recorder rec;
  DeviceFrameSource source(rec);
  source.consume(bytes(stream), 1);
  ASSERT_EQ(rec.frames.size(), 2u);
  ASSERT_EQ(rec.frames[0].missing_size(), 41);
  EXPECT_TRUE(rec.frames[0].missing(7));
  EXPECT_TRUE(std::isnan(rec.frames[0].xyz(3 * 7)));
  EXPECT_FALSE(rec.frames[0].missing(6));
  EXPECT_TRUE(std::isnan(rec.frames[1].xyz(3 * 2 + 2)));
  EXPECT_EQ(rec.frames[1].residual(2), -1.0f);
}

TEST(DeviceFrameSource, DetachDropsPartialMessageAndCounterBaseline) {
  const Walk& w = walk();
  std::string stream;
  DeviceFrameEncoder::appendDescriptor(w.info, stream);
  DeviceFrameEncoder::appendFrame(40, w.frame(0), stream);
  std::string partial;
  DeviceFrameEncoder::appendFrame(41, w.frame(1), partial);
  Recorder rec;
  DeviceFrameSource source(rec);
  source.consume(bytes(stream), 1);
  source.consume(bytes(partial).first(partial.size() / 2), 2);
  source.detach();  // unplugged mid-frame
  std::string resumed;
  DeviceFrameEncoder::appendFrame(0, w.frame(2), resumed);  // device restarted its numbering
  source.consume(bytes(resumed), 3);
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames[1].source_frame(), 0);
  EXPECT_EQ(source.counters().gaps, 0u);
  EXPECT_EQ(source.counters().counter_resets, 0u);
  EXPECT_EQ(source.decoder().counters().skipped_bytes, partial.size() / 2);
}
}  // namespace ASPACE_TEST_FILE
