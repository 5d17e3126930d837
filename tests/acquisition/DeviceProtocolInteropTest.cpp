// The documented framing, written by a second, independent implementation: fuzz/seeds/usb_decoder
// (Python: protobuf encoded by hand, CRC-32 from zlib) turns the real walk
// data/trc/opensim/subject01_walk1.trc into device byte streams as firmware would. The C++ path
// must read them: every frame of the whole walk, and the expected rejections in the damaged ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/TrcReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;

namespace {

struct Recorder : FrameSink {
  void onSourceState(aspace::proto::SourceState, const std::string&) override {}  // DeviceFrameSource never calls it
  std::vector<aspace::proto::SessionInfo> descriptors;
  std::vector<aspace::proto::MarkerFrame> frames;
  void onDescriptor(const aspace::proto::SessionInfo& info) override { descriptors.push_back(info); }
  void onFrame(aspace::proto::MarkerFrame& frame) override { frames.push_back(frame); }
};

const std::filesystem::path& seedDir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::path(::testing::TempDir()) / ("usb_seeds_" + std::to_string(::getpid()));
    const std::string cmd = "python3 " + std::string(ASPACE_SOURCE_DIR) + "/fuzz/seeds/usb_decoder " + d.string() + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) return std::filesystem::path();
    return d;
  }();
  return dir;
}

/// Runs a seed (minus its chunk-size byte) through DeviceFrameSource in 64-byte transfers.
DeviceSourceCounters run(const std::string& name, Recorder& rec, DeviceDecoderCounters* decoder = nullptr) {
  std::ifstream in(seedDir() / name, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  const std::string data = s.str().substr(1);
  DeviceFrameSource source(rec);
  for (std::size_t at = 0; at < data.size(); at += 64)
    source.consume({reinterpret_cast<const std::uint8_t*>(data.data()) + at, std::min<std::size_t>(64, data.size() - at)}, 1);
  if (decoder) *decoder = source.decoder().counters();
  return source.counters();
}

}  // namespace

TEST(DeviceProtocolInterop, IndependentEncoderWholeWalk) {
  if (seedDir().empty()) GTEST_SKIP() << "python3 could not run fuzz/seeds/usb_decoder";
  const Recording trc = TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
  Recorder rec;
  const auto c = run("walk_whole", rec);
  ASSERT_EQ(rec.descriptors.size(), 1u);
  EXPECT_EQ(rec.descriptors[0].labels_size(), 41);
  EXPECT_EQ(rec.descriptors[0].labels(0), trc.markers.labels[0]);
  EXPECT_EQ(rec.descriptors[0].rate_hz(), 60.0);
  EXPECT_EQ(rec.descriptors[0].subject(), "subject01");
  // Every row of the file (151 at 60 Hz), positions equal to the C++ TRC reader's to float precision.
  ASSERT_EQ(rec.frames.size(), 151u);
  EXPECT_EQ(rec.frames[1].time_s(), 0.017);  // golden: row 2 of the file reads "2 0.017000 ..."
  EXPECT_EQ(c.invalid, 0u);
  EXPECT_EQ(c.gaps, 0u);
  for (int f = 0; f < 151; ++f) {
    ASSERT_EQ(rec.frames[f].xyz_size(), 123);
    EXPECT_EQ(rec.frames[f].source_frame(), f);
    EXPECT_NEAR(rec.frames[f].time_s(), trc.timeOfRow(f), 0.0005);  // the file's Time column has 3 decimals
    for (int m = 0; m < 41; ++m) {
      EXPECT_EQ(rec.frames[f].missing(m), trc.markers.isMissing(f, m));
      if (!trc.markers.isMissing(f, m)) {
        ASSERT_NEAR(rec.frames[f].xyz(3 * m + 2), trc.markers.positions(f, 3 * m + 2), 1e-6) << f << " " << m;
      }
    }
  }
}

TEST(DeviceProtocolInterop, IndependentEncoderDamagedStreams) {
  if (seedDir().empty()) GTEST_SKIP() << "python3 could not run fuzz/seeds/usb_decoder";
  {
    Recorder rec;
    DeviceDecoderCounters d;
    run("walk_bad_crc", rec, &d);
    EXPECT_EQ(rec.frames.size(), 2u);  // frames 0 and 2; frame 1 corrupted
    EXPECT_EQ(d.bad_payload, 1u);
  }
  {
    Recorder rec;
    DeviceDecoderCounters d;
    run("walk_huge_length", rec, &d);
    EXPECT_EQ(d.bad_length, 1u);
    EXPECT_EQ(rec.descriptors.size(), 1u);
    ASSERT_EQ(rec.frames.size(), 1u);
    EXPECT_EQ(rec.frames[0].source_frame(), 3);
  }
  {
    Recorder rec;
    DeviceDecoderCounters d;
    run("walk_garbage", rec, &d);
    EXPECT_EQ(rec.frames.size(), 12u);
    EXPECT_EQ(d.skipped_bytes, 12u * 4u + [] { unsigned n = 0; for (unsigned i = 0; i < 12; ++i) n += i % 23; return n; }());
  }
  {
    Recorder rec;
    DeviceDecoderCounters d;
    run("walk_truncated", rec, &d);
    EXPECT_EQ(rec.frames.size(), 1u);
  }
  {
    Recorder rec;
    const auto c = run("walk_no_descriptor", rec);
    EXPECT_EQ(rec.frames.size(), 0u);
    EXPECT_EQ(c.before_descriptor, 3u);
  }
}
}  // namespace ASPACE_TEST_FILE
