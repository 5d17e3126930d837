// The NatNet decoder and encoder on real Motive 2.1 traffic (NatNet 3.0, data/natnet/): every
// packet of the capture decoded and encoded back byte for byte; the single packets against the
// full-precision values in data/SOURCES.md; the 2.x and 4.x layouts on synthetic packets (no real
// traffic of those versions is at hand); malformed packets refused with a message, never a crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "NatNetTestData.h"
#include "aspace/acquisition/natnet/NatNetDecoder.h"
#include "aspace/acquisition/natnet/NatNetEncoder.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition::natnet;
using aspace::test::asPrinted;
using aspace::test::natnetPacket;
using aspace::test::natnetTraffic;
using ::testing::HasSubstr;

namespace {

std::span<const std::uint8_t> span(const std::vector<std::uint8_t>& v) { return {v.data(), v.size()}; }

std::uint16_t id(MessageId m) { return static_cast<std::uint16_t>(m); }

template <class T>
const T& bodyOf(const Packet& p) {
  const T* t = std::get_if<T>(&p.body);
  if (!t) throw std::runtime_error("packet " + messageName(p.id) + " has another body");
  return *t;
}

void setLength(std::vector<std::uint8_t>& packet) {
  const std::size_t n = packet.size() - 4;
  packet[2] = static_cast<std::uint8_t>(n);
  packet[3] = static_cast<std::uint8_t>(n >> 8);
}

}  // namespace

TEST(NatNetRealTraffic, EveryPacketDecodesAndEncodesBackByteForByte) {
  const auto& traffic = natnetTraffic();
  ASSERT_EQ(traffic.size(), 550u);
  const NatNetDecoder decoder(Version(3, 0));
  const NatNetEncoder encoder(Version(3, 0));
  std::map<std::uint16_t, int> by_id;
  std::vector<std::int32_t> frame_numbers;
  std::set<std::vector<std::uint8_t>> distinct_frames;
  std::vector<std::uint8_t> encoded;
  for (std::size_t i = 0; i < traffic.size(); ++i) {
    const auto& bytes = traffic[i].payload;
    Packet p;
    ASSERT_NO_THROW(p = decoder.decode(span(bytes))) << "packet " << i;
    ++by_id[p.id];
    encoder.encode(p, encoded);
    ASSERT_EQ(encoded, bytes) << "packet " << i << " (" << messageName(p.id) << ") re-encoded differs";
    if (p.id == id(MessageId::FrameOfData)) {
      frame_numbers.push_back(bodyOf<FrameOfData>(p).frame_number);
      distinct_frames.insert(bytes);
      // The reusing frame decoder gives the same value.
      FrameOfData again;
      decoder.decodeFrame(span(bytes), again);
      EXPECT_EQ(again, bodyOf<FrameOfData>(p));
    }
  }
  // Discovery, connect, two server infos, 4 requests and 3 responses, 9 echoes each way, model
  // definitions asked for and sent, one unrecognised request, and 518 frames.
  EXPECT_EQ(by_id, (std::map<std::uint16_t, int>{{id(MessageId::Connect), 1},
                                                 {id(MessageId::ServerInfo), 2},
                                                 {id(MessageId::Request), 4},
                                                 {id(MessageId::Response), 3},
                                                 {id(MessageId::RequestModelDef), 1},
                                                 {id(MessageId::ModelDef), 1},
                                                 {id(MessageId::FrameOfData), 518},
                                                 {id(MessageId::EchoRequest), 9},
                                                 {id(MessageId::EchoResponse), 9},
                                                 {id(MessageId::Discovery), 1},
                                                 {id(MessageId::UnrecognizedRequest), 1}}));
  ASSERT_EQ(frame_numbers.size(), 518u);
  for (std::size_t k = 0; k < frame_numbers.size(); ++k) EXPECT_EQ(frame_numbers[k], 162734 + static_cast<int>(k));
  EXPECT_EQ(distinct_frames.size(), 518u) << "every frame packet differs from every other";
}

TEST(NatNetRealTraffic, SinglePacketsAreThoseOfTheCapture) {
  std::set<std::vector<std::uint8_t>> captured;
  for (const auto& d : natnetTraffic()) captured.insert(d.payload);
  for (const char* name : {"connect_packet_v3.bin", "discovery_packet_v3.bin", "echorequest_packet_v3.bin",
                           "echoresponse_packet_v3.bin", "mocapframe_packet_v3.bin", "modeldef_packet_v3.bin",
                           "requestmodeldef_packet_v3.bin", "serverinfo_packet_v3.bin"})
    EXPECT_TRUE(captured.count(natnetPacket(name))) << name;
  // The occluded-marker frame comes from another session of the same set-up.
  EXPECT_FALSE(captured.count(natnetPacket("mocapframe_packet_occluded_v3.bin")));
}

TEST(NatNetRealTraffic, ServerInfoGivesTheClockAndWhereFramesGo) {
  const NatNetDecoder decoder(Version(3, 0));
  const ServerInfo s = decoder.decodeServerInfo(span(natnetPacket("serverinfo_packet_v3.bin")));
  EXPECT_EQ(s.sender.name(), "Motive");
  EXPECT_EQ(s.sender.app_version, Version(2, 1, 0, 0));
  EXPECT_EQ(s.sender.natnet_version, Version(3, 0, 0, 0));
  ASSERT_TRUE(s.has_connection_info);
  EXPECT_EQ(s.clock_frequency_hz, 3312787u);
  EXPECT_EQ(s.data_port, 1511);
  EXPECT_EQ(s.multicast, 1);
  EXPECT_EQ(s.multicast_group, (std::array<std::uint8_t, 4>{239, 255, 42, 99}));
  EXPECT_TRUE(s.extra.empty());
  // Motive does not clear its name buffer: the bytes after "Motive\0" are kept, so it re-encodes.
  EXPECT_NE(s.sender.name_field[7], 0);
}

TEST(NatNetRealTraffic, ClientPacketsAndEchoes) {
  const NatNetDecoder decoder(Version(3, 0));
  for (const char* name : {"connect_packet_v3.bin", "discovery_packet_v3.bin"}) {
    const Packet p = decoder.decode(span(natnetPacket(name)));
    const auto& s = bodyOf<Sender>(p);
    EXPECT_EQ(s.name(), "NatNetLib") << name;
    EXPECT_EQ(s.app_version, Version(3, 0, 0, 0));
    EXPECT_EQ(s.natnet_version, Version(3, 0, 0, 0));
  }
  const Packet req = decoder.decode(span(natnetPacket("echorequest_packet_v3.bin")));
  const Packet resp = decoder.decode(span(natnetPacket("echoresponse_packet_v3.bin")));
  EXPECT_EQ(bodyOf<EchoRequest>(req).client_stamp, bodyOf<EchoResponse>(resp).client_stamp);
  EXPECT_EQ(bodyOf<EchoRequest>(req).client_stamp, 0x109a664eu);
  EXPECT_EQ(bodyOf<EchoResponse>(resp).server_stamp, 0x149cde48504u);
  const Packet rmd = decoder.decode(span(natnetPacket("requestmodeldef_packet_v3.bin")));
  EXPECT_EQ(rmd.id, id(MessageId::RequestModelDef));
  EXPECT_TRUE(bodyOf<RawPayload>(rmd).bytes.empty());
  // The requests SampleClient sent, and Motive's answers (frame rate 120 as a float).
  std::vector<std::string> requests;
  std::vector<std::vector<std::uint8_t>> responses;
  for (const auto& d : natnetTraffic()) {
    const Packet p = decoder.decode(span(d.payload));
    if (p.id == id(MessageId::Request)) requests.push_back(bodyOf<TextMessage>(p).text);
    if (p.id == id(MessageId::Response)) responses.push_back(bodyOf<RawPayload>(p).bytes);
  }
  ASSERT_EQ(requests.size(), 4u);
  EXPECT_THAT(requests[0], ::testing::StartsWith("service20,-1,"));
  EXPECT_EQ(requests[1], "FrameRate");
  EXPECT_EQ(requests[2], "AnalogSamplesPerMocapFrame");
  EXPECT_EQ(requests[3], "TestRequest");
  ASSERT_EQ(responses.size(), 3u);
  EXPECT_EQ(responses[1], (std::vector<std::uint8_t>{0x00, 0x00, 0xf0, 0x42}));  // 120.0f
}

TEST(NatNetRealTraffic, ModelDefinitionsNameTheRigidBodyAndItsMarkers) {
  const NatNetDecoder decoder(Version(3, 0));
  const ModelDefinitions m = decoder.decodeModelDefinitions(span(natnetPacket("modeldef_packet_v3.bin")));
  ASSERT_EQ(m.datasets.size(), 3u);
  const auto& rb = std::get<RigidBodyDescription>(m.datasets[0]);
  EXPECT_EQ(rb.name, "RaceQuad");
  EXPECT_EQ(rb.id, 2);
  EXPECT_EQ(rb.parent_id, -1);
  EXPECT_EQ(rb.offset, (Vec3{0, 0, 0}));
  ASSERT_EQ(rb.markers.size(), 5u);
  // SampleClient printed these offsets to 2 decimals.
  const char* printed[5][3] = {{"0.16", "0.04", "-0.03"}, {"-0.03", "0.04", "-0.02"}, {"0.19", "-0.03", "0.15"},
                               {"-0.07", "0.00", "0.03"}, {"-0.06", "-0.03", "-0.14"}};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(asPrinted(rb.markers[k].offset.x, printed[k][0]), printed[k][0]) << k;
    EXPECT_EQ(asPrinted(rb.markers[k].offset.y, printed[k][1]), printed[k][1]) << k;
    EXPECT_EQ(asPrinted(rb.markers[k].offset.z, printed[k][2]), printed[k][2]) << k;
    EXPECT_EQ(rb.markers[k].active_label, 0);
  }
  const auto& quad = std::get<MarkerSetDescription>(m.datasets[1]);
  EXPECT_EQ(quad.name, "RaceQuad");
  EXPECT_EQ(quad.markers, (std::vector<std::string>{"Marker1", "Marker2", "Marker3", "Marker4", "Marker5"}));
  const auto& all = std::get<MarkerSetDescription>(m.datasets[2]);
  EXPECT_EQ(all.name, "all");
  EXPECT_EQ(all.markers,
            (std::vector<std::string>{"RaceQuad_1", "RaceQuad_2", "RaceQuad_3", "RaceQuad_4", "RaceQuad_5"}));
}

namespace {
// |value - listed| within one unit of the listed value's last digit: SOURCES.md lists python_natnet's
// values, some rounded and some cut at their last digit.
::testing::AssertionResult listedAs(double value, const std::string& listed) {
  const auto dot = listed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(listed.size() - dot - 1);
  const double unit = std::pow(10.0, -decimals);
  if (std::abs(value - std::stod(listed)) <= unit) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << asPrinted(value, listed) << " is not " << listed << " to its last digit";
}
}  // namespace

TEST(NatNetRealTraffic, MocapFrameMatchesTheFullPrecisionValues) {
  // data/SOURCES.md, natnet: the values python_natnet's tests check for this packet.
  const NatNetDecoder decoder(Version(3, 0));
  FrameOfData f;
  decoder.decodeFrame(span(natnetPacket("mocapframe_packet_v3.bin")), f);
  EXPECT_EQ(f.frame_number, 162734);
  EXPECT_TRUE(f.marker_sets.empty());
  EXPECT_EQ(f.other_markers.size(), 5u);
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  const RigidBodyData& rb = f.rigid_bodies[0];
  EXPECT_EQ(rb.id, 2);
  EXPECT_TRUE(listedAs(rb.position.x, "0.1744466"));
  EXPECT_TRUE(listedAs(rb.position.y, "1.4471314"));
  EXPECT_TRUE(listedAs(rb.position.z, "-0.7343040"));
  EXPECT_TRUE(listedAs(rb.orientation.x, "-0.05459423"));
  EXPECT_TRUE(listedAs(rb.orientation.y, "0.5099482"));
  EXPECT_TRUE(listedAs(rb.orientation.z, "0.04370357"));
  EXPECT_TRUE(listedAs(rb.orientation.w, "-0.8573577"));
  EXPECT_TRUE(listedAs(rb.mean_error, "0.0005152203"));
  EXPECT_TRUE(rb.trackingValid());
  EXPECT_TRUE(f.skeletons.empty());
  ASSERT_EQ(f.labelled_markers.size(), 6u);
  const LabelledMarker& m0 = f.labelled_markers[0];
  EXPECT_EQ(m0.modelId(), 2);
  EXPECT_EQ(m0.markerId(), 1);
  EXPECT_TRUE(listedAs(m0.position.x, "0.1272162"));
  EXPECT_TRUE(listedAs(m0.position.y, "1.5050275"));
  EXPECT_TRUE(listedAs(m0.position.z, "-0.8858284"));
  EXPECT_TRUE(listedAs(m0.size, "0.02143982"));
  EXPECT_EQ(m0.params, 10);  // point-cloud solved, has model
  EXPECT_TRUE(listedAs(m0.residual, "0.0002074828"));
  const LabelledMarker& m5 = f.labelled_markers[5];
  EXPECT_EQ(m5.modelId(), 0);
  EXPECT_EQ(m5.markerId(), 50007);
  EXPECT_TRUE(listedAs(m5.position.x, "0.1708117"));
  EXPECT_TRUE(listedAs(m5.position.y, "1.5076591"));
  EXPECT_TRUE(listedAs(m5.position.z, "-0.8402346"));
  EXPECT_TRUE(listedAs(m5.size, "0.02015734"));
  EXPECT_EQ(m5.params, 18);  // point-cloud solved, unlabelled
  EXPECT_TRUE(listedAs(m5.residual, "0.0005593782"));
  EXPECT_TRUE(f.force_plates.empty());
  EXPECT_TRUE(f.devices.empty());
  EXPECT_TRUE(listedAs(f.timestamp, "1356.117"));
  EXPECT_EQ(f.mid_exposure_ticks, 1416497730518u);
  EXPECT_EQ(f.data_received_ticks, 1416497745808u);
  EXPECT_EQ(f.transmit_ticks, 1416497748722u);
  EXPECT_EQ(f.params, 0);
  // Camera exposure to transmit at Motive's 3312787 Hz clock: 5.50 ms, as SampleClient's "System latency".
  EXPECT_EQ(asPrinted((f.transmit_ticks - f.mid_exposure_ticks) * 1000.0 / 3312787.0, "5.50"), "5.50");
  EXPECT_EQ(asPrinted((f.transmit_ticks - f.data_received_ticks) * 1000.0 / 3312787.0, "0.88"), "0.88");
}

TEST(NatNetRealTraffic, OccludedMarkerIsFlaggedAndMarkerSetsAreRead) {
  const NatNetDecoder decoder(Version(3, 0));
  FrameOfData f;
  decoder.decodeFrame(span(natnetPacket("mocapframe_packet_occluded_v3.bin")), f);
  EXPECT_EQ(f.frame_number, 269007);
  ASSERT_EQ(f.marker_sets.size(), 2u);
  EXPECT_EQ(f.marker_sets[0].name, "FakeTree");
  EXPECT_EQ(f.marker_sets[1].name, "all");
  EXPECT_EQ(f.marker_sets[0].markers.size(), 5u);
  EXPECT_EQ(f.marker_sets[0].markers, f.marker_sets[1].markers);
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  EXPECT_EQ(f.rigid_bodies[0].id, 7);
  ASSERT_EQ(f.labelled_markers.size(), 4u);  // marker 1 of the body is not in the frame at all
  EXPECT_EQ(f.labelled_markers[0].modelId(), 7);
  EXPECT_EQ(f.labelled_markers[0].markerId(), 2);
  EXPECT_EQ(f.labelled_markers[0].params, 11);
  EXPECT_TRUE(f.labelled_markers[0].occluded());
  for (int k = 1; k < 4; ++k) {
    EXPECT_EQ(f.labelled_markers[k].markerId(), k + 2);
    EXPECT_FALSE(f.labelled_markers[k].occluded());
  }
  EXPECT_EQ(asPrinted(f.timestamp, "8966.900"), "8966.900");
}

// ---- malformed packets ----

TEST(NatNetMalformed, EveryTruncationOfARealFrameOrDefinitionIsRefusedWithAMessage) {
  const NatNetDecoder decoder(Version(3, 0));
  for (const char* name : {"mocapframe_packet_v3.bin", "mocapframe_packet_occluded_v3.bin", "modeldef_packet_v3.bin"}) {
    const auto whole = natnetPacket(name);
    for (std::size_t n = 4; n < whole.size(); ++n) {
      std::vector<std::uint8_t> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n));
      setLength(cut);
      try {
        (void)decoder.decode(span(cut));
        ADD_FAILURE() << name << " cut to " << n << " bytes was accepted";
      } catch (const NatNetError& e) {
        EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("expected"), HasSubstr("needs at least"))) << e.what();
      }
    }
    // As sent but with one more byte: refused too (a frame ends with its end-of-data tag).
    auto longer = whole;
    longer.push_back(0);
    setLength(longer);
    EXPECT_THROW((void)decoder.decode(span(longer)), NatNetError) << name;
  }
}

TEST(NatNetMalformed, HeaderLengthMustMatchTheDatagram) {
  const NatNetDecoder decoder(Version(3, 0));
  auto p = natnetPacket("mocapframe_packet_v3.bin");
  p.pop_back();
  try {
    (void)decoder.decode(span(p));
    FAIL();
  } catch (const NatNetError& e) {
    EXPECT_STREQ(e.what(), "FrameOfData: header says 332 payload bytes, the packet holds 331");
  }
  EXPECT_THROW((void)NatNetDecoder::messageId(std::span<const std::uint8_t>(p.data(), 3)), NatNetError);
}

TEST(NatNetMalformed, HugeOrNegativeCountsAreRefusedBeforeAnythingIsSized) {
  const NatNetDecoder decoder(Version(3, 0));
  auto p = natnetPacket("mocapframe_packet_v3.bin");
  // Labelled marker count at byte 122 (after 5 other markers, 1 rigid body, 0 skeletons).
  ASSERT_EQ(p[122], 6);
  for (std::uint32_t huge : {0x7fffffffu, 0x80000000u, 7u}) {
    auto q = p;
    for (int k = 0; k < 4; ++k) q[122 + k] = static_cast<std::uint8_t>(huge >> (8 * k));
    try {
      FrameOfData f;
      decoder.decodeFrame(span(q), f);
      FAIL() << huge;
    } catch (const NatNetError& e) {
      if (huge == 0x7fffffffu) {
        EXPECT_THAT(e.what(), HasSubstr("FrameOfData (NatNet 3.0), byte 122: labelled marker count 2147483647 needs at "
                                        "least 55834574822 bytes, 210 left"));
      }
      if (huge == 0x80000000u) {
        EXPECT_THAT(e.what(), HasSubstr("expected a count >= 0, found -2147483648"));
      }
      if (huge == 7u) {
        EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("expected"), HasSubstr("needs at least")));
      }
    }
  }
}

TEST(NatNetMalformed, AStringWithoutItsNulIsRefused) {
  const NatNetDecoder decoder(Version(3, 0));
  auto p = natnetPacket("modeldef_packet_v3.bin");
  // Replace every NUL from the last marker name on: the name runs off the end.
  for (std::size_t k = p.size() - 11; k < p.size(); ++k)
    if (p[k] == 0) p[k] = 'x';
  try {
    (void)decoder.decodeModelDefinitions(span(p));
    FAIL();
  } catch (const NatNetError& e) {
    EXPECT_THAT(e.what(), HasSubstr("marker set marker name: expected a NUL-terminated string"));
  }
}

TEST(NatNetMalformed, UnsupportedVersionsAreRefused) {
  EXPECT_THROW(NatNetDecoder(Version(1, 4)), std::invalid_argument);
  EXPECT_EQ(NatNetDecoder(Version(9, 9)).version(), Version(4, 1));
  EXPECT_EQ(Version::parse("3.0"), Version(3, 0));
  EXPECT_EQ(Version::parse("4.1.0.0"), Version(4, 1));
  EXPECT_THROW(Version::parse("3.x"), std::invalid_argument);
  EXPECT_THROW(Version::parse("300"), std::invalid_argument);
  EXPECT_THROW(Version::parse(""), std::invalid_argument);
}

// ---- other versions, synthetic ----

namespace {

RigidBodyData body(int id, bool with_markers) {
  RigidBodyData b;
  b.id = id;
  b.position = {0.1f * id, 1.5f, -0.25f};
  b.orientation = {0.0f, 0.5f, 0.0f, -0.8660254f};
  b.mean_error = 0.0005f;
  b.params = 1;
  if (with_markers) b.markers = {{{0.1f, 0.2f, 0.3f}, 1, 0.014f}, {{0.4f, 0.5f, 0.6f}, 2, 0.015f}};
  return b;
}

// A frame with every section filled, holding only what version `v` can carry.
FrameOfData richFrame(const Version& v) {
  FrameOfData f;
  f.frame_number = 4242;
  f.marker_sets = {{"Walker", {{0.1f, 0.9f, 0.2f}, {0.2f, 1.0f, 0.3f}}}, {"all", {{0.1f, 0.9f, 0.2f}}}};
  f.other_markers = {{-1.0f, 0.5f, 2.0f}};
  f.rigid_bodies = {body(3, !v.atLeast(3, 0))};
  if (!v.atLeast(2, 0)) f.rigid_bodies[0].mean_error = 0;
  if (!v.atLeast(2, 0))
    for (auto& m : f.rigid_bodies[0].markers) m.id = 0, m.size = 0;
  if (!v.atLeast(2, 6)) f.rigid_bodies[0].params = 0;
  if (v.atLeast(2, 1)) {
    SkeletonData s;
    s.id = 9;
    s.bones = {f.rigid_bodies[0], f.rigid_bodies[0]};
    s.bones[1].id = 4;
    f.skeletons = {s};
  }
  if (v.atLeast(4, 1)) {
    f.asset_count = 1;
    f.assets = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  }
  if (v.atLeast(2, 3)) {
    LabelledMarker m;
    m.id = (9 << 16) | 3;
    m.position = {0.3f, 0.2f, 0.1f};
    m.size = 0.014f;
    m.params = v.atLeast(2, 6) ? std::int16_t(MarkerParams::kOccluded | MarkerParams::kHasModel) : std::int16_t(0);
    m.residual = v.atLeast(3, 0) ? 0.00025f : 0.0f;
    f.labelled_markers = {m, m};
    f.labelled_markers[1].id = (9 << 16) | 4;
  }
  if (v.atLeast(2, 9)) f.force_plates = {{1, {{1.0f, 2.0f}, {3.0f, 4.0f}, {}}}};
  if (v.atLeast(2, 11)) f.devices = {{2, {{5.0f}}}};
  f.timecode = 0x01020304;
  f.timecode_subframe = 5;
  f.timestamp = v.atLeast(2, 7) ? 12.345678901234 : static_cast<double>(12.345678f);
  if (v.atLeast(3, 0)) f.mid_exposure_ticks = 1000, f.data_received_ticks = 1500, f.transmit_ticks = 1600;
  if (v.atLeast(4, 1)) f.precision_seconds = 77, f.precision_fraction = 0x80000000u;
  f.params = FrameParams::kModelListChanged;
  return f;
}

ModelDefinitions richDefinitions(const Version& v) {
  ModelDefinitions m;
  m.datasets.push_back(MarkerSetDescription{"Walker", {"LASI", "RASI"}});
  RigidBodyDescription rb;
  rb.name = v.atLeast(2, 0) ? "Pelvis" : "";
  rb.id = 3;
  rb.parent_id = -1;
  rb.offset = {0.0f, 0.1f, 0.0f};
  if (v.atLeast(3, 0)) rb.markers = {{{0.1f, 0.0f, 0.0f}, 0, v.atLeast(4, 0) ? "M1" : ""}, {{0.0f, 0.1f, 0.0f}, 7, ""}};
  m.datasets.push_back(rb);
  SkeletonDescription sk;
  sk.name = "Walker";
  sk.id = 9;
  sk.bones = {rb, rb};
  sk.bones[1].id = 4;
  sk.bones[1].parent_id = 3;
  m.datasets.push_back(sk);
  ForcePlateDescription fp;
  fp.id = 1;
  fp.serial = "FP-0001";
  fp.width = 0.6f, fp.length = 0.4f;
  fp.calibration[0] = 1.0f, fp.calibration[143] = 2.0f;
  fp.corners[2] = {0.6f, 0.0f, 0.4f};
  fp.plate_type = 2;
  fp.channels = {"Fx", "Fy", "Fz"};
  m.datasets.push_back(fp);
  m.datasets.push_back(DeviceDescription{2, "EMG", "E-1", 1, 1, {"ch1"}});
  m.datasets.push_back(CameraDescription{"Cam 1", {1, 2, 3}, {0, 0, 0, 1}});
  if (v.atLeast(4, 1)) m.datasets.push_back(OtherDescription{6, {1, 2, 3, 4}});
  return m;
}

}  // namespace

TEST(NatNetSynthetic, EachVersionsLayoutRoundTrips) {
  for (const Version v : {Version(2, 0), Version(2, 1), Version(2, 3), Version(2, 6), Version(2, 7), Version(2, 9),
                          Version(2, 11), Version(3, 0), Version(3, 1), Version(4, 0), Version(4, 1)}) {
    SCOPED_TRACE(v.str());
    const NatNetEncoder encoder(v);
    const NatNetDecoder decoder(v);
    std::vector<std::uint8_t> bytes, again;
    const FrameOfData f = richFrame(v);
    encoder.encodeFrame(f, bytes);
    FrameOfData back;
    decoder.decodeFrame(span(bytes), back);
    EXPECT_EQ(back, f);
    encoder.encodeFrame(back, again);
    EXPECT_EQ(again, bytes);
    const Packet defs{id(MessageId::ModelDef), richDefinitions(v)};
    encoder.encode(defs, bytes);
    EXPECT_EQ(decoder.decode(span(bytes)), defs);
  }
}

TEST(NatNetSynthetic, LayoutSizesPerVersion) {
  // Sizes worked out by hand from the documented layout (docs/natnet.md) for a frame of one
  // labelled marker and nothing else: what each version adds is where it is documented to be.
  FrameOfData f;
  LabelledMarker m;
  m.id = 1;
  f.labelled_markers = {m};
  const auto size = [&](Version v) {
    std::vector<std::uint8_t> b;
    NatNetEncoder(v).encodeFrame(f, b);
    return b.size();
  };
  // header 4, frame 4, marker sets 4, other 4, rigid bodies 4, timecode 8, params 2, end tag 4 = 34
  EXPECT_EQ(size(Version(2, 0)), 34u + 4);                   // float timestamp
  EXPECT_EQ(size(Version(2, 1)), 34u + 4 + 4);               // + skeleton count
  EXPECT_EQ(size(Version(2, 3)), 34u + 4 + 4 + 4 + 20);      // + labelled markers (id, xyz, size)
  EXPECT_EQ(size(Version(2, 6)), 34u + 4 + 4 + 4 + 22);      // + marker params
  EXPECT_EQ(size(Version(2, 7)), 34u + 8 + 4 + 4 + 22);      // double timestamp
  EXPECT_EQ(size(Version(2, 9)), 34u + 8 + 4 + 4 + 22 + 4);  // + force plates
  EXPECT_EQ(size(Version(2, 11)), 34u + 8 + 4 + 4 + 22 + 8); // + devices
  EXPECT_EQ(size(Version(3, 0)), 34u + 8 + 4 + 4 + 26 + 8 + 24);  // + residual, 3 clock stamps
  // 4.1: a size after each of the 7 section counts, the asset section (count + size), precision stamp.
  EXPECT_EQ(size(Version(4, 1)), 34u + 8 + 4 + 4 + 26 + 8 + 24 + 7 * 4 + 8 + 8);
}

TEST(NatNetSynthetic, WhatALayoutCannotCarryIsRefused) {
  FrameOfData f;
  f.rigid_bodies = {body(1, true)};
  std::vector<std::uint8_t> b;
  EXPECT_THROW(NatNetEncoder(Version(3, 0)).encodeFrame(f, b), NatNetError);
  f.other_markers.resize(6000);  // 72 kB
  f.rigid_bodies.clear();
  try {
    NatNetEncoder(Version(3, 0)).encodeFrame(f, b);
    FAIL();
  } catch (const NatNetError& e) {
    EXPECT_THAT(e.what(), HasSubstr("more than the 65507 a UDP datagram can carry"));
  }
  // Before 4.1 an unknown dataset type cannot be skipped by a reader: neither written nor read.
  ModelDefinitions m;
  m.datasets.push_back(OtherDescription{6, {1}});
  EXPECT_THROW(NatNetEncoder(Version(3, 0)).encode({id(MessageId::ModelDef), m}, b), NatNetError);
  const std::vector<std::uint8_t> unknown{5, 0, 12, 0, 1, 0, 0, 0, 6, 0, 0, 0, 0, 0, 0, 0};
  try {
    (void)NatNetDecoder(Version(3, 0)).decode(span(unknown));
    FAIL();
  } catch (const NatNetError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dataset type 6: expected 0-5"));
  }
  EXPECT_EQ(NatNetDecoder(Version(4, 1)).decode(span(unknown)).id, id(MessageId::ModelDef)) << "4.1 skips it";
}
}  // namespace ASPACE_TEST_FILE
