// NatNetClient fed the real Motive 2.1 traffic (data/natnet/traffic.pcapng) packet by packet at
// its capture times, as its sockets would hand it over: what it sends, the descriptor it builds
// from the real model definitions (labels RaceQuad:Marker1..5 at Motive's 120 Hz), every frame
// after it as a MarkerFrame with the decoded positions and residuals in label order, the exposure
// time from Motive's clock. Then what the real traffic does not show, on edited copies of it:
// frames lost, the tracked-models-changed flag, a restarted timeline, silence and reconnection,
// malformed packets, an occluded marker.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "NatNetTestData.h"
#include "aspace/acquisition/natnet/NatNetClient.h"
#include "aspace/acquisition/natnet/NatNetDecoder.h"
#include "aspace/acquisition/natnet/NatNetEncoder.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::acquisition::natnet;
using ::testing::HasSubstr;

namespace {

struct RecordingSink : acquisition::FrameSink {
  std::vector<proto::SessionInfo> descriptors;
  std::vector<proto::MarkerFrame> frames;
  std::vector<std::pair<proto::SourceState, std::string>> states;
  void onDescriptor(const proto::SessionInfo& d) override { descriptors.push_back(d); }
  void onFrame(proto::MarkerFrame& f) override { frames.push_back(f); }
  void onSourceState(proto::SourceState s, const std::string& detail) override { states.emplace_back(s, detail); }
};

struct Harness {
  RecordingSink sink;
  std::vector<std::vector<std::uint8_t>> sent;
  NatNetClient client{sink, [this](std::span<const std::uint8_t> p) { sent.emplace_back(p.begin(), p.end()); },
                      "192.168.0.106:1510"};
  std::vector<std::uint16_t> sentIds() const {
    std::vector<std::uint16_t> ids;
    for (const auto& p : sent) ids.push_back(NatNetDecoder::messageId({p.data(), p.size()}));
    return ids;
  }
  void feed(const std::vector<std::uint8_t>& packet, std::int64_t t) {
    client.tick(t);
    client.consume({packet.data(), packet.size()}, t);
  }
};

std::uint16_t id(MessageId m) { return static_cast<std::uint16_t>(m); }

// The server's side of the capture (what a client receives), with times relative to its start
// (from 100 s, so the echo responses to the real client's stamps cannot pass for round trips).
std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>> serverPackets() {
  std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>> out;
  const auto& traffic = aspace::test::natnetTraffic();
  const std::int64_t t0 = static_cast<std::int64_t>(traffic.front().time_ns);
  for (const auto& d : traffic)
    if (d.source == "192.168.0.106") out.emplace_back(static_cast<std::int64_t>(d.time_ns) - t0 + 100'000'000'000, d.payload);
  return out;
}

std::vector<std::uint8_t> reencodeFrame(const std::vector<std::uint8_t>& packet, auto&& edit) {
  FrameOfData f;
  NatNetDecoder(Version(3, 0)).decodeFrame({packet.data(), packet.size()}, f);
  edit(f);
  std::vector<std::uint8_t> out;
  NatNetEncoder(Version(3, 0)).encodeFrame(f, out);
  return out;
}

}  // namespace

TEST(NatNetClientRealTraffic, ConnectsDescribesAndPublishesEveryFrameAfterTheDefinitions) {
  Harness h;
  const auto packets = serverPackets();
  ASSERT_EQ(packets.size(), 2u + 3 + 1 + 9 + 1 + 518);  // infos, responses, unrecognised, echoes, model def, frames
  h.client.tick(packets.front().first - 1'000'000);
  ASSERT_EQ(h.sentIds(), (std::vector<std::uint16_t>{id(MessageId::Connect)}));
  const auto connect = NatNetDecoder().decode({h.sent[0].data(), h.sent[0].size()});
  EXPECT_EQ(std::get<Sender>(connect.body).name(), "aspace");
  EXPECT_EQ(std::get<Sender>(connect.body).natnet_version, Version(3, 0));
  for (const auto& [t, p] : packets) h.feed(p, t);

  // Once connected: the definitions, the frame rate, and echoes every 250 ms.
  const auto ids = h.sentIds();
  EXPECT_EQ(std::count(ids.begin(), ids.end(), id(MessageId::RequestModelDef)), 1);
  EXPECT_GE(std::count(ids.begin(), ids.end(), id(MessageId::Request)), 1);
  EXPECT_GE(std::count(ids.begin(), ids.end(), id(MessageId::EchoRequest)), 8);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), id(MessageId::KeepAlive)), 0) << "Motive said it multicasts";
  ASSERT_GE(h.sink.states.size(), 2u);
  EXPECT_EQ(h.sink.states[0].second, "waiting for NatNet server 192.168.0.106:1510");
  EXPECT_EQ(h.sink.states[1].first, proto::SOURCE_CONNECTED);
  EXPECT_EQ(h.sink.states[1].second,
            "connected: Motive 2.1.0.0 (NatNet 3.0.0.0) at 192.168.0.106:1510; frames multicast to 239.255.42.99, data "
            "port 1511; clock 3312787 Hz");

  ASSERT_EQ(h.sink.descriptors.size(), 1u);
  const proto::SessionInfo& d = h.sink.descriptors[0];
  EXPECT_EQ(std::vector<std::string>(d.labels().begin(), d.labels().end()),
            (std::vector<std::string>{"RaceQuad:Marker1", "RaceQuad:Marker2", "RaceQuad:Marker3", "RaceQuad:Marker4",
                                      "RaceQuad:Marker5"}));
  EXPECT_EQ(d.rate_hz(), 120.0);  // Motive's answer to FrameRate
  EXPECT_EQ(d.units(), "m");
  EXPECT_EQ(d.up_axis(), "y");
  EXPECT_EQ(d.source(), proto::SOURCE_DEVICE);
  EXPECT_EQ(d.source_name(), "natnet 192.168.0.106:1510");

  // Frames before the model definitions arrived are held back; every one after is published.
  const NatNetCounters& c = h.client.counters();
  EXPECT_EQ(c.frames_seen, 518u);
  EXPECT_EQ(c.frames_early, 5u);
  ASSERT_EQ(h.sink.frames.size(), 513u);
  EXPECT_EQ(c.frames, 513u);
  EXPECT_EQ(c.gaps, 0u);
  EXPECT_EQ(c.malformed, 0u);
  EXPECT_EQ(c.unlabelled_markers, 513u) << "marker 50007 of model 0 in every frame";
  EXPECT_EQ(c.unknown_markers, 0u);
  // SampleClient found Motive by Discovery (whose ServerInfo connects us), then waited 2.5 s before
  // it connected: silence, so the client said so and connected again.
  EXPECT_EQ(c.reconnects, 1u);
  const NatNetDecoder decoder(Version(3, 0));
  std::size_t k = 0;
  for (const auto& [t, p] : packets) {
    if (NatNetDecoder::messageId({p.data(), p.size()}) != id(MessageId::FrameOfData)) continue;
    FrameOfData f;
    decoder.decodeFrame({p.data(), p.size()}, f);
    if (f.frame_number < 162739) continue;
    ASSERT_LT(k, h.sink.frames.size());
    const proto::MarkerFrame& m = h.sink.frames[k];
    SCOPED_TRACE("frame " + std::to_string(f.frame_number));
    EXPECT_EQ(m.source_frame(), f.frame_number);
    EXPECT_EQ(m.frame(), k);
    EXPECT_EQ(m.pass(), 0u);
    EXPECT_EQ(m.time_s(), f.timestamp);
    ASSERT_EQ(m.xyz_size(), 15);
    for (int j = 0; j < 5; ++j) {
      const LabelledMarker& lm = f.labelled_markers[j];
      ASSERT_EQ(lm.markerId(), j + 1);
      EXPECT_FALSE(m.missing(j));
      EXPECT_EQ(m.xyz(3 * j), lm.position.x);
      EXPECT_EQ(m.xyz(3 * j + 1), lm.position.y);
      EXPECT_EQ(m.xyz(3 * j + 2), lm.position.z);
      EXPECT_EQ(m.residual(j), lm.residual);
    }
    // Exposure = arrival - (transmit - mid-exposure) at 3312787 Hz (echoes answered another
    // client's stamps, so no transit is known).
    const double motive_latency_ns = double(f.transmit_ticks - f.mid_exposure_ticks) * 1e9 / 3312787.0;
    EXPECT_EQ(m.latency().arrived_ns(), t);
    EXPECT_EQ(m.capture_ns(), t - static_cast<std::int64_t>(motive_latency_ns));
    EXPECT_GT(motive_latency_ns, 4e6);
    EXPECT_LT(motive_latency_ns, 7e6);
    ++k;
  }
  EXPECT_EQ(k, 513u);
}

TEST(NatNetClientRealTraffic, LostFramesAreCountedAsGaps) {
  Harness h;
  int frame_index = 0;
  for (const auto& [t, p] : serverPackets()) {
    if (NatNetDecoder::messageId({p.data(), p.size()}) == id(MessageId::FrameOfData)) {
      const int i = frame_index++;
      if (i == 100 || i == 200 || i == 201 || i == 202) continue;  // lost on the way
    }
    h.feed(p, t);
  }
  EXPECT_EQ(h.client.counters().gaps, 2u);
  EXPECT_EQ(h.client.counters().frames_lost, 4u);
  EXPECT_EQ(h.client.sourceCounters().gaps, 2u);
  EXPECT_EQ(h.client.sourceCounters().frames_lost, 4u);
  EXPECT_EQ(h.sink.frames.size(), 509u);
}

TEST(NatNetClientRealTraffic, AFrameDeliveredTwiceIsPublishedOnce) {
  // Every real frame arriving twice (a unicast server sending to two of the client's addresses):
  // the bus carries each once, and neither a gap nor a restart is counted.
  Harness h;
  for (const auto& [t, p] : serverPackets()) {
    h.feed(p, t);
    if (NatNetDecoder::messageId({p.data(), p.size()}) == id(MessageId::FrameOfData)) h.feed(p, t + 1000);
  }
  EXPECT_EQ(h.sink.frames.size(), 513u);
  EXPECT_EQ(h.client.counters().duplicates, 518u);
  EXPECT_EQ(h.client.counters().gaps, 0u);
  EXPECT_EQ(h.client.counters().timeline_restarts, 0u);
  for (std::size_t k = 1; k < h.sink.frames.size(); ++k) {
    ASSERT_EQ(h.sink.frames[k].source_frame(), h.sink.frames[k - 1].source_frame() + 1) << "frame " << k;
    ASSERT_EQ(h.sink.frames[k].pass(), 0u);
  }
}

TEST(NatNetClientRealTraffic, ModelsChangedFlagRereadsTheDefinitionsAndANewLayoutIsANewDescriptor) {
  Harness h;
  const auto packets = serverPackets();
  std::vector<std::uint8_t> defs;
  int frame_index = 0;
  std::int64_t last_t = 0;
  for (const auto& [t, p] : packets) {
    const std::uint16_t pid = NatNetDecoder::messageId({p.data(), p.size()});
    if (pid == id(MessageId::ModelDef)) defs = p;
    if (pid == id(MessageId::FrameOfData) && frame_index++ == 300) {
      const auto before = h.sent.size();
      h.feed(reencodeFrame(p, [](FrameOfData& f) { f.params |= FrameParams::kModelListChanged; }), t);
      h.client.tick(t + 1);
      ASSERT_GT(h.sent.size(), before);
      EXPECT_EQ(NatNetDecoder::messageId({h.sent.back().data(), h.sent.back().size()}), id(MessageId::RequestModelDef));
      // Motive answers with a second rigid body and its marker set.
      ModelDefinitions m = NatNetDecoder(Version(3, 0)).decodeModelDefinitions({defs.data(), defs.size()});
      RigidBodyDescription wand;
      wand.name = "Wand";
      wand.id = 3;
      m.datasets.push_back(wand);
      m.datasets.push_back(MarkerSetDescription{"Wand", {"Wand_Tip", "Wand_End"}});
      std::vector<std::uint8_t> bytes;
      NatNetEncoder(Version(3, 0)).encode({id(MessageId::ModelDef), m}, bytes);
      h.feed(bytes, t + 2);
      continue;
    }
    h.feed(p, t);
    last_t = t;
  }
  (void)last_t;
  EXPECT_EQ(h.client.counters().models_changed, 1u);
  ASSERT_EQ(h.sink.descriptors.size(), 2u);
  const auto& d = h.sink.descriptors[1];
  EXPECT_EQ(d.labels_size(), 7);
  EXPECT_EQ(d.labels(5), "Wand:Tip");  // Motive's "Wand_" prefix dropped
  EXPECT_EQ(d.labels(6), "Wand:End");
  // Frames after the change carry the new layout; the body's markers keep their slots.
  EXPECT_EQ(h.sink.frames.back().xyz_size(), 21);
  EXPECT_TRUE(h.sink.frames.back().missing(5));
  EXPECT_FALSE(h.sink.frames.back().missing(0));
  EXPECT_EQ(h.sink.frames.size(), 513u) << "the flagged frame is published too";
}

TEST(NatNetClientRealTraffic, ARestartedTimelineIsANewPassAndSilenceReconnects) {
  Harness h;
  const auto packets = serverPackets();
  std::int64_t end = 0;
  for (const auto& [t, p] : packets) {
    h.feed(p, t);
    end = t;
  }
  ASSERT_EQ(h.sink.frames.size(), 513u);
  // Motive goes quiet: after 0.5 s the client says so and connects again every 250 ms.
  const auto before = h.sent.size();
  h.client.tick(end + 400'000'000);
  EXPECT_EQ(h.sink.states.back().first, proto::SOURCE_CONNECTED);
  h.client.tick(end + 600'000'000);
  EXPECT_EQ(h.sink.states.back().first, proto::SOURCE_DISCONNECTED);
  EXPECT_THAT(h.sink.states.back().second, HasSubstr("no packets from NatNet server 192.168.0.106:1510 for 0.5 s"));
  h.client.tick(end + 850'000'000);
  h.client.tick(end + 1'100'000'000);
  std::vector<std::uint16_t> after;
  for (std::size_t k = before; k < h.sent.size(); ++k)
    after.push_back(NatNetDecoder::messageId({h.sent[k].data(), h.sent[k].size()}));
  EXPECT_GE(std::count(after.begin(), after.end(), id(MessageId::Connect)), 3);
  EXPECT_EQ(h.client.counters().reconnects, 2u);  // the first after the capture's discovery (see above)
  // Motive is back with its frame numbers from 1: server info, definitions, then frames of pass 1.
  const std::int64_t back = end + 1'200'000'000;
  std::vector<std::uint8_t> info, defs;
  std::vector<std::vector<std::uint8_t>> frames;
  for (const auto& [t, p] : packets) {
    const auto pid = NatNetDecoder::messageId({p.data(), p.size()});
    if (pid == id(MessageId::ServerInfo)) info = p;
    if (pid == id(MessageId::ModelDef)) defs = p;
    if (pid == id(MessageId::FrameOfData) && frames.size() < 10) frames.push_back(p);
  }
  h.feed(reencodeFrame(frames[0], [](FrameOfData& f) { f.frame_number = 1; }), back);  // before the info: held
  h.feed(info, back + 1'000'000);
  EXPECT_EQ(h.sink.states.back().first, proto::SOURCE_CONNECTED);
  h.feed(reencodeFrame(frames[1], [](FrameOfData& f) { f.frame_number = 2; }), back + 2'000'000);  // no definitions yet: held
  h.feed(defs, back + 3'000'000);
  for (int i = 2; i < 10; ++i)
    h.feed(reencodeFrame(frames[i], [i](FrameOfData& f) { f.frame_number = i + 1; f.timestamp = i / 120.0; }),
           back + (3 + i) * 1'000'000);
  EXPECT_EQ(h.sink.descriptors.size(), 1u) << "same definitions: the session goes on";
  ASSERT_EQ(h.sink.frames.size(), 513u + 8);
  EXPECT_EQ(h.sink.frames.back().pass(), 1u);
  EXPECT_EQ(h.sink.frames.back().source_frame(), 10);
  EXPECT_EQ(h.sink.frames.back().frame(), 520u);
  EXPECT_EQ(h.client.counters().timeline_restarts, 1u);
  EXPECT_EQ(h.client.counters().gaps, 0u);
}

TEST(NatNetClientRealTraffic, MalformedPacketsAreCountedAndSkipped) {
  Harness h;
  const auto packets = serverPackets();
  int frame_index = 0;
  for (const auto& [t, p] : packets) {
    if (NatNetDecoder::messageId({p.data(), p.size()}) == id(MessageId::FrameOfData) && frame_index++ % 50 == 25) {
      auto cut = p;
      cut.resize(cut.size() - 7);
      cut[2] = static_cast<std::uint8_t>(cut.size() - 4);
      cut[3] = static_cast<std::uint8_t>((cut.size() - 4) >> 8);
      h.feed(cut, t);  // a frame cut short, header adjusted: its layout breaks
      h.feed({0xff}, t);  // not even a header
      continue;
    }
    h.feed(p, t);
  }
  EXPECT_EQ(h.client.counters().malformed, 20u);  // frames 25, 75, ..., 475, each cut and with a stray byte
  EXPECT_EQ(h.client.sourceCounters().errors, 20u);
  EXPECT_THAT(h.client.lastError(), HasSubstr("expected"));
  EXPECT_EQ(h.sink.frames.size(), 513u - 10);
  EXPECT_EQ(h.client.counters().gaps, 10u) << "each refused frame leaves a hole in the numbering";
}

TEST(NatNetClientRealTraffic, EchoesWithStampsItNeverSentAreNoRoundTrips) {
  // The real session, then echo responses whose returned stamp is in the future, far in the past,
  // or beyond any int64 (the fuzzer's find: the subtraction overflowed): none is a round trip.
  Harness h;
  std::int64_t last = 0;
  for (const auto& [t, p] : serverPackets()) h.feed(p, last = t);
  ASSERT_EQ(h.client.transitNs(), 0) << "the capture's echoes answer another client's stamps";
  const NatNetEncoder encoder(Version(3, 0));
  for (const std::uint64_t stamp : {std::uint64_t(last) + 5'000'000, std::uint64_t(last) - 5'000'000'000,
                                    std::uint64_t(1) << 63 | 12345, ~std::uint64_t(0)}) {
    std::vector<std::uint8_t> echo;
    encoder.encode({id(MessageId::EchoResponse), EchoResponse{stamp, 77}}, echo);
    h.feed(echo, last + 1'000'000);
  }
  EXPECT_EQ(h.client.transitNs(), 0);
  EXPECT_EQ(h.client.counters().malformed, 0u);
  // One it did send, answered 2 ms later, is.
  std::vector<std::uint8_t> echo;
  encoder.encode({id(MessageId::EchoResponse), EchoResponse{std::uint64_t(last), 77}}, echo);
  h.feed(echo, last + 2'000'000);
  EXPECT_EQ(h.client.transitNs(), 1'000'000);
}

TEST(NatNetClientRealTraffic, AnOccludedMarkerAndOneNotInTheFrameAreMissing) {
  // The occluded-marker packet's session: rigid body FakeTree (id 7) of 5 markers.
  Harness h;
  const auto info_packet = aspace::test::natnetPacket("serverinfo_packet_v3.bin");
  const ServerInfo info = NatNetDecoder().decodeServerInfo({info_packet.data(), info_packet.size()});
  std::vector<std::uint8_t> bytes;
  NatNetEncoder(Version(3, 0)).encode({id(MessageId::ServerInfo), info}, bytes);
  h.feed(bytes, 1'000'000'000);
  ModelDefinitions m;
  RigidBodyDescription tree;
  tree.name = "FakeTree";
  tree.id = 7;
  m.datasets.push_back(tree);
  m.datasets.push_back(MarkerSetDescription{"FakeTree", {"Marker1", "Marker2", "Marker3", "Marker4", "Marker5"}});
  m.datasets.push_back(MarkerSetDescription{"all", {"FakeTree_1", "FakeTree_2", "FakeTree_3", "FakeTree_4", "FakeTree_5"}});
  NatNetEncoder(Version(3, 0)).encode({id(MessageId::ModelDef), m}, bytes);
  h.feed(bytes, 1'001'000'000);
  NatNetEncoder::responseFloat(120.0f, bytes);
  h.feed(bytes, 1'002'000'000);
  ASSERT_EQ(h.sink.descriptors.size(), 1u);
  const auto packet = aspace::test::natnetPacket("mocapframe_packet_occluded_v3.bin");
  h.feed(packet, 1'003'000'000);
  ASSERT_EQ(h.sink.frames.size(), 1u);
  const proto::MarkerFrame& f = h.sink.frames[0];
  EXPECT_EQ(f.source_frame(), 269007);
  EXPECT_TRUE(f.missing(0)) << "marker 1 is not among the frame's labelled markers";
  EXPECT_TRUE(f.missing(1)) << "marker 2 is flagged occluded";
  EXPECT_TRUE(std::isnan(f.xyz(3)));
  EXPECT_EQ(f.residual(1), -1.0f);
  for (int j = 2; j < 5; ++j) EXPECT_FALSE(f.missing(j)) << j;
  EXPECT_FLOAT_EQ(f.xyz(6), -0.12027807533740997f);
  EXPECT_EQ(h.client.counters().occluded_markers, 1u);
}
}  // namespace ASPACE_TEST_FILE
