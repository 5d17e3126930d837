// Topic and WireCodec: round trips of real frames, and every kind of bad input counted, not thrown.
#include <gtest/gtest.h>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/WireCodec.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::stream;
namespace proto = aspace::proto;

namespace {
proto::MarkerFrame realFrame(int k) {
  static const aspace::acquisition::FileFrameSource source(
      aspace::acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  proto::MarkerFrame frame;
  source.fill(k, 0, frame);
  frame.set_session("walk1");
  frame.set_sequence(k);
  WireCodec::stamp(frame);
  return frame;
}
}  // namespace

TEST(Topic, BuildAndParse) {
  EXPECT_EQ(Topic::build(TopicKind::Frames, "walk1"), "frames/walk1");
  EXPECT_EQ(Topic::build(TopicKind::Phase, "a.b-c_d"), "phase/a.b-c_d");
  EXPECT_EQ(Topic::build(TopicKind::Events, "s"), "events/s");
  EXPECT_EQ(Topic::build(TopicKind::Session, "s"), "session/s");
  EXPECT_EQ(Topic::prefix(TopicKind::Events), "events/");
  const auto t = Topic::parse("session/walk1");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->kind, TopicKind::Session);
  EXPECT_EQ(t->session, "walk1");
  EXPECT_FALSE(Topic::parse("frames/"));
  EXPECT_FALSE(Topic::parse("frames"));
  EXPECT_FALSE(Topic::parse("frame/walk1"));
  EXPECT_FALSE(Topic::parse("frames/a/b"));
  EXPECT_FALSE(Topic::parse(std::string("frames/a\0b", 10)));
  EXPECT_FALSE(Topic::parse("frames/" + std::string(65, 'x')));
  EXPECT_TRUE(Topic::parse("frames/" + std::string(64, 'x')));
  EXPECT_THROW(Topic::build(TopicKind::Frames, "a b"), std::invalid_argument);
}

TEST(WireCodec, RoundTripsARealFrame) {
  const proto::MarkerFrame sent = realFrame(1);
  const std::string payload = sent.SerializeAsString();
  WireCodec codec;
  Envelope out;
  ASSERT_EQ(codec.decode("frames/walk1", payload, out), DecodeStatus::Ok) << codec.lastError();
  ASSERT_TRUE(std::holds_alternative<proto::MarkerFrame>(out.message));
  const auto& got = std::get<proto::MarkerFrame>(out.message);
  EXPECT_EQ(got.sequence(), 1u);
  EXPECT_EQ(got.xyz_size(), 123);
  EXPECT_FLOAT_EQ(got.xyz(0), 0.620292240f);  // R.ASIS x, row 3 of the file
  EXPECT_EQ(out.topic.session, "walk1");
  EXPECT_EQ(codec.counters().decoded, 1u);
  EXPECT_EQ(codec.counters().garbage + codec.counters().wrong_schema, 0u);
  // Frame payload of 41 markers: the size the relay benchmark uses.
  EXPECT_GT(payload.size(), 41u * 12u);
}

TEST(WireCodec, CountsGarbageAndWrongSchema) {
  WireCodec codec;
  Envelope out;
  const std::string good = realFrame(2).SerializeAsString();
  EXPECT_EQ(codec.decode("nonsense", good, out), DecodeStatus::Garbage);
  EXPECT_EQ(codec.decode("frames/walk1", "\xff\xff\xff\xff\xff", out), DecodeStatus::Garbage);
  EXPECT_EQ(codec.decode("frames/walk1", good.substr(0, good.size() / 2), out), DecodeStatus::Garbage);

  proto::MarkerFrame future = realFrame(3);
  future.mutable_schema()->set_major(2);
  EXPECT_EQ(codec.decode("frames/walk1", future.SerializeAsString(), out), DecodeStatus::WrongSchema);
  EXPECT_NE(codec.lastError().find("schema major 2, expected 1"), std::string::npos) << codec.lastError();
  proto::MarkerFrame unversioned = realFrame(4);
  unversioned.clear_schema();
  EXPECT_EQ(codec.decode("frames/walk1", unversioned.SerializeAsString(), out), DecodeStatus::WrongSchema);
  // A frame of another session on this topic, and a PhaseEvent sent on a frames topic.
  EXPECT_EQ(codec.decode("frames/other", good, out), DecodeStatus::WrongSchema);
  proto::PhaseEvent event;
  WireCodec::stamp(event);
  event.set_session("walk2");
  event.mutable_stride()->set_stride(3);
  EXPECT_EQ(codec.decode("frames/walk1", event.SerializeAsString(), out), DecodeStatus::WrongSchema);

  EXPECT_EQ(codec.counters().garbage, 3u);
  EXPECT_EQ(codec.counters().wrong_schema, 4u);
  EXPECT_EQ(codec.counters().decoded, 0u);
  // And a good message still decodes afterwards.
  EXPECT_EQ(codec.decode("frames/walk1", good, out), DecodeStatus::Ok);
  EXPECT_EQ(codec.counters().decoded, 1u);
}

TEST(WireCodec, DecodesEveryKind) {
  WireCodec codec;
  Envelope out;
  proto::PhaseEvent event;
  WireCodec::stamp(event);
  event.set_session("s");
  event.mutable_keyframe()->set_index(4);
  event.mutable_keyframe()->set_time_s(1.25);
  ASSERT_EQ(codec.decode("events/s", event.SerializeAsString(), out), DecodeStatus::Ok);
  const auto& e = std::get<proto::PhaseEvent>(out.message);
  EXPECT_EQ(e.kind_case(), proto::PhaseEvent::kKeyframe);
  EXPECT_EQ(e.keyframe().index(), 4u);
  proto::PhaseState state;
  WireCodec::stamp(state);
  state.set_session("s");
  state.set_phase(0.25);
  state.mutable_latency()->set_capture_ns(7);
  ASSERT_EQ(codec.decode("phase/s", state.SerializeAsString(), out), DecodeStatus::Ok);
  EXPECT_EQ(std::get<proto::PhaseState>(out.message).latency().capture_ns(), 7);
  proto::SessionInfo info;
  WireCodec::stamp(info);
  info.set_session("s");
  info.add_labels("LHEE");
  ASSERT_EQ(codec.decode("session/s", info.SerializeAsString(), out), DecodeStatus::Ok);
  EXPECT_EQ(std::get<proto::SessionInfo>(out.message).labels(0), "LHEE");
}
}  // namespace ASPACE_TEST_FILE
