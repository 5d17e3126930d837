// The USB device framing on byte streams made from a real walk (data/trc/opensim/subject01_walk1.trc
// replayed through FileFrameSource, as a device would stream it): split at every offset, packed,
// garbage in between, corrupted checksums, truncation, absurd lengths; and the CRC's check value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "aspace/acquisition/Crc32.h"
#include "aspace/acquisition/DeviceFrameDecoder.h"
#include "aspace/acquisition/DeviceFrameEncoder.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "common/AllocationCounter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;

namespace {

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

/// The real walk as a device would send it: descriptor, then frames with counters 0..n-1.
struct WalkStream {
  std::string bytes;
  std::vector<std::size_t> offsets;  // start of every message
  std::vector<std::string> payloads;
  int frames = 0;
  int markers = 0;
};

const WalkStream& walk() {
  static const WalkStream w = [] {
    WalkStream s;
    const Recording rec = TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
    const FileFrameSource source(rec, 30.0);
    const aspace::proto::SessionInfo info = source.sessionInfo("walk", false);
    s.offsets.push_back(0);
    s.payloads.push_back(info.SerializeAsString());
    DeviceFrameEncoder::appendDescriptor(info, s.bytes);
    s.markers = info.labels_size();
    s.frames = source.framesPerPass();
    aspace::proto::MarkerFrame frame;
    for (int k = 0; k < s.frames; ++k) {
      source.fill(k, 0, frame);
      s.offsets.push_back(s.bytes.size());
      s.payloads.push_back(frame.SerializeAsString());
      DeviceFrameEncoder::appendFrame(static_cast<std::uint32_t>(k), frame, s.bytes);
    }
    return s;
  }();
  return w;
}

struct Collected {
  std::vector<DeviceMessageType> types;
  std::vector<std::uint32_t> counters;
  std::vector<std::string> payloads;
  void operator()(const DeviceMessage& m) {
    types.push_back(m.type);
    counters.push_back(m.counter);
    payloads.emplace_back(reinterpret_cast<const char*>(m.payload.data()), m.payload.size());
  }
};

void expectAccounted(const DeviceFrameDecoder& d) {
  const auto& c = d.counters();
  EXPECT_EQ(c.bytes, c.message_bytes + c.skipped_bytes + d.buffered());
}

void expectWholeWalk(const Collected& got) {
  const WalkStream& w = walk();
  ASSERT_EQ(got.payloads.size(), w.payloads.size());
  EXPECT_EQ(got.types[0], DeviceMessageType::Descriptor);
  for (std::size_t i = 1; i < got.payloads.size(); ++i) {
    EXPECT_EQ(got.types[i], DeviceMessageType::Frame);
    EXPECT_EQ(got.counters[i], i - 1);
  }
  EXPECT_EQ(got.payloads, w.payloads);
}

}  // namespace

TEST(Crc32, CheckValueAndIncremental) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc32::of(bytes(check)), 0xCBF43926u);
  EXPECT_EQ(Crc32::of({}), 0x00000000u);
  // Slicing-by-8 against the byte-wise tail on every length and split of a real payload.
  const std::string& p = walk().payloads[1];
  for (std::size_t cut = 0; cut <= 64; ++cut) {
    auto s = Crc32::update(Crc32::start(), bytes(p).first(cut));
    s = Crc32::update(s, bytes(p).subspan(cut));
    EXPECT_EQ(Crc32::finish(s), Crc32::of(bytes(p))) << cut;
  }
}

TEST(DeviceFrameEncoder, WorkedExampleBytes) {
  // The worked example of docs/usb-device-protocol.md, byte for byte: frame message, counter 7,
  // payload MarkerFrame{schema {major: 1}, frame: 7, xyz: [0.5, 1.0, 0.25], missing: [false]}.
  aspace::proto::MarkerFrame f;
  f.mutable_schema()->set_major(1);
  f.set_frame(7);
  for (float v : {0.5f, 1.0f, 0.25f}) f.add_xyz(v);
  f.add_missing(false);
  std::string out;
  DeviceFrameEncoder::appendFrame(7, f, out);
  const std::uint8_t expected[] = {
      0x41, 0x53, 0x50, 0x55, 0x01, 0x02, 0x17, 0x00, 0x07, 0x00, 0x00, 0x00, 0x89, 0x1f, 0xaf, 0x68,  // header
      0x0a, 0x02, 0x08, 0x01, 0x28, 0x07, 0x52, 0x0c, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x80, 0x3f,  // payload
      0x00, 0x00, 0x80, 0x3e, 0x5a, 0x01, 0x00,                                                        //
      0x84, 0xdc, 0x6f, 0x83};                                                                         // payload CRC
  ASSERT_EQ(out.size(), sizeof expected);
  EXPECT_EQ(std::memcmp(out.data(), expected, sizeof expected), 0);
  EXPECT_EQ(Crc32::of({expected, 12}), 0x68AF1F89u);
  EXPECT_EQ(Crc32::of({expected + 16, 23}), 0x836FDC84u);
  // And it decodes back to that message.
  DeviceFrameDecoder d;
  Collected got;
  d.feed(expected, got);
  ASSERT_EQ(got.payloads.size(), 1u);
  EXPECT_EQ(got.counters[0], 7u);
  aspace::proto::MarkerFrame back;
  ASSERT_TRUE(back.ParseFromString(got.payloads[0]));
  EXPECT_EQ(back.xyz(2), 0.25f);
  std::string too_big(DeviceProtocol::kMaxPayload + 1, 'x');
  EXPECT_THROW(DeviceFrameEncoder::append(DeviceMessageType::Frame, 0, bytes(too_big), out), std::length_error);
}

TEST(DeviceFrameDecoder, RealWalkInOneChunk) {
  const WalkStream& w = walk();
  // Golden: subject01_walk1.trc is 151 rows at 60 Hz (2.5 s) of 41 markers -> 76 frames at 30 Hz.
  EXPECT_EQ(w.markers, 41);
  EXPECT_EQ(w.frames, 76);
  DeviceFrameDecoder d;
  Collected got;
  d.feed(bytes(w.bytes), got);
  expectWholeWalk(got);
  EXPECT_EQ(d.counters().messages, 77u);
  EXPECT_EQ(d.counters().skipped_bytes, 0u);
  EXPECT_EQ(d.buffered(), 0u);
  expectAccounted(d);
}

TEST(DeviceFrameDecoder, SplitAtEveryOffset) {
  const WalkStream& w = walk();
  const std::string head = w.bytes.substr(0, w.offsets[4]);  // descriptor + 3 frames
  for (std::size_t cut = 0; cut <= head.size(); ++cut) {
    DeviceFrameDecoder d;
    Collected got;
    d.feed(bytes(head).first(cut), got);
    d.feed(bytes(head).subspan(cut), got);
    ASSERT_EQ(got.payloads.size(), 4u) << "cut at " << cut;
    for (int i = 0; i < 4; ++i) ASSERT_EQ(got.payloads[i], w.payloads[i]) << "cut at " << cut;
    ASSERT_EQ(d.buffered(), 0u);
    ASSERT_EQ(d.counters().skipped_bytes, 0u);
  }
}

TEST(DeviceFrameDecoder, ByteByByteAndRandomTransferSizes) {
  const WalkStream& w = walk();
  {
    DeviceFrameDecoder d;
    Collected got;
    for (std::size_t i = 0; i < w.bytes.size(); ++i) d.feed(bytes(w.bytes).subspan(i, 1), got);
    expectWholeWalk(got);
  }
  std::mt19937 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    DeviceFrameDecoder d;
    Collected got;
    std::uniform_int_distribution<std::size_t> size(1, 3 * 16384);
    for (std::size_t at = 0; at < w.bytes.size();) {
      const std::size_t n = std::min(size(rng), w.bytes.size() - at);
      d.feed(bytes(w.bytes).subspan(at, n), got);
      at += n;
    }
    expectWholeWalk(got);
    expectAccounted(d);
  }
}

TEST(DeviceFrameDecoder, GarbageBetweenFramesIsSkippedExactly) {
  const WalkStream& w = walk();
  std::mt19937 rng(42);
  std::string stream;
  std::uint64_t garbage = 0;
  // Garbage made to look like the start of a message: magic prefixes, a full magic with a bad
  // header, random bytes.
  const std::string magic = "ASPU";
  for (std::size_t i = 0; i + 1 < w.offsets.size(); ++i) {
    std::string g;
    switch (i % 4) {
      case 0: g = magic.substr(0, 1 + i % 3); break;
      case 1: g = magic + std::string("\x01\x02\x10\x00\x00\x00\x00\x00\xde\xad\xbe\xef", 12); break;
      case 2: for (int k = 0; k < 37; ++k) g.push_back(char(rng())); break;
      case 3: g = ""; break;
    }
    stream += g;
    garbage += g.size();
    stream += w.bytes.substr(w.offsets[i], w.offsets[i + 1] - w.offsets[i]);
  }
  stream += w.bytes.substr(w.offsets.back());
  DeviceFrameDecoder d;
  Collected got;
  for (std::size_t at = 0; at < stream.size(); at += 509) d.feed(bytes(stream).subspan(at, std::min<std::size_t>(509, stream.size() - at)), got);
  expectWholeWalk(got);
  EXPECT_EQ(d.counters().skipped_bytes, garbage);
  EXPECT_EQ(d.counters().bad_header, 19u);  // one fake header every fourth gap: gaps 1, 5, ..., 73
  expectAccounted(d);
}

TEST(DeviceFrameDecoder, CorruptedChecksumsDropOnlyThatMessage) {
  const WalkStream& w = walk();
  std::string stream = w.bytes;
  // Frame 3 (message 4): flip a payload byte. Frame 10 (message 11): flip its stored header CRC.
  stream[w.offsets[4] + 16 + 5] ^= 0x40;
  stream[w.offsets[11] + 13] ^= 0x01;
  DeviceFrameDecoder d;
  Collected got;
  d.feed(bytes(stream), got);
  ASSERT_EQ(got.payloads.size(), w.payloads.size() - 2);
  EXPECT_EQ(d.counters().bad_payload, 1u);
  EXPECT_EQ(d.counters().bad_header, 1u);
  EXPECT_EQ(d.lastError(), "header CRC mismatch");
  EXPECT_EQ(got.counters[4], 4u);   // 3 is gone
  EXPECT_EQ(got.counters[10], 11u); // 10 is gone
  EXPECT_EQ(d.counters().skipped_bytes, (w.offsets[5] - w.offsets[4]) + (w.offsets[12] - w.offsets[11]));
  expectAccounted(d);
}

TEST(DeviceFrameDecoder, TruncatedFrameWaitsThenResetDropsIt) {
  const WalkStream& w = walk();
  const std::size_t cut = w.offsets[3] + 100;  // inside frame 2
  DeviceFrameDecoder d;
  Collected got;
  d.feed(bytes(w.bytes).first(cut), got);
  EXPECT_EQ(got.payloads.size(), 3u);
  EXPECT_EQ(d.buffered(), 100u);
  d.reset();  // the device went away mid-frame
  EXPECT_EQ(d.buffered(), 0u);
  EXPECT_EQ(d.counters().skipped_bytes, 100u);
  // A returning device starts with a fresh message: decoded normally.
  d.feed(bytes(w.bytes).subspan(w.offsets[5], w.offsets[6] - w.offsets[5]), got);
  ASSERT_EQ(got.payloads.size(), 4u);
  EXPECT_EQ(got.payloads[3], w.payloads[5]);
  expectAccounted(d);
}

TEST(DeviceFrameDecoder, HugeLengthIsRejectedAtTheHeaderWithoutWaitingOrAllocating) {
  const WalkStream& w = walk();
  // A header with a valid CRC but length 65535: rejected at once, so the frame right behind it
  // comes out in the same feed.
  std::uint8_t h[16] = {0x41, 0x53, 0x50, 0x55, 0x01, 0x02, 0xFF, 0xFF, 0, 0, 0, 0};
  const std::uint32_t crc = Crc32::of({h, 12});
  for (int i = 0; i < 4; ++i) h[12 + i] = std::uint8_t(crc >> (8 * i));
  std::string stream(reinterpret_cast<const char*>(h), 16);
  stream += w.bytes.substr(w.offsets[1], w.offsets[2] - w.offsets[1]);
  DeviceFrameDecoder d(4096);  // a device-specific lower limit works the same way
  Collected got;
  got.payloads.reserve(4);
  got.types.reserve(4);
  got.counters.reserve(4);
  // Warm up the sink's own storage, then count allocations of the decoder alone.
  long allocations = -1;
  {
    struct Count { int n = 0; void operator()(const DeviceMessage&) { ++n; } } counted;
    aspace::testing::AllocationCounter counter;
    d.feed(bytes(stream), counted);
    allocations = counter.count();
    EXPECT_EQ(counted.n, 1);
  }
  // Only lastError()'s text (a to_string and the concatenation), never a buffer for the length.
  if (aspace::testing::allocationCountingAvailable()) {
    EXPECT_LE(allocations, 2);
  }
  EXPECT_EQ(d.counters().bad_length, 1u);
  EXPECT_EQ(d.lastError(), "payload length 65535 exceeds the limit of 4096");
  EXPECT_EQ(d.counters().skipped_bytes, 16u);
  EXPECT_EQ(d.buffered(), 0u);
  EXPECT_THROW(DeviceFrameDecoder(DeviceProtocol::kMaxPayload + 1), std::invalid_argument);
}

TEST(DeviceFrameDecoder, SteadyStateAllocatesNothing) {
  if (!aspace::testing::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  const WalkStream& w = walk();
  DeviceFrameDecoder d;
  std::size_t n = 0;
  auto sink = [&](const DeviceMessage&) { ++n; };
  aspace::testing::AllocationCounter counter;
  for (std::size_t at = 0; at < w.bytes.size(); at += 512) d.feed(bytes(w.bytes).subspan(at, std::min<std::size_t>(512, w.bytes.size() - at)), sink);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(n, w.payloads.size());
}

TEST(DeviceFrameDecoder, OtherVersionsAndUnknownTypesAreSkipped) {
  const WalkStream& w = walk();
  auto header = [](std::uint8_t version, std::uint8_t type, std::uint16_t length) {
    std::uint8_t h[16] = {0x41, 0x53, 0x50, 0x55, version, type, std::uint8_t(length), std::uint8_t(length >> 8), 0, 0, 0, 0};
    const std::uint32_t crc = Crc32::of({h, 12});
    for (int i = 0; i < 4; ++i) h[12 + i] = std::uint8_t(crc >> (8 * i));
    return std::string(reinterpret_cast<const char*>(h), 16);
  };
  std::string stream = header(2, 2, 0) + std::string(4, '\0');  // version 2: resync past it
  std::string unknown;
  DeviceFrameEncoder::append(static_cast<DeviceMessageType>(9), 0, bytes(std::string("abc")), unknown);
  stream += unknown;
  stream += w.bytes.substr(w.offsets[1], w.offsets[2] - w.offsets[1]);
  DeviceFrameDecoder d;
  Collected got;
  d.feed(bytes(stream), got);
  ASSERT_EQ(got.payloads.size(), 1u);
  EXPECT_EQ(got.payloads[0], w.payloads[1]);
  EXPECT_EQ(d.counters().bad_version, 1u);
  EXPECT_EQ(d.counters().unknown_type, 1u);
  EXPECT_EQ(d.counters().skipped_bytes, 20u + unknown.size());
  expectAccounted(d);
}
}  // namespace ASPACE_TEST_FILE
