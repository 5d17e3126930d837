// Publisher, Subscriber, StateServer and StateClient in one process over TCP loopback: the
// snapshot protocol (DEALER and REQ clients, bad requests, absent server) and high-water-mark
// drops seen as sequence gaps, with the publisher never blocking.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/StateClient.h"
#include "aspace/stream/StateServer.h"
#include "aspace/stream/Subscriber.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::stream;
namespace proto = aspace::proto;

namespace {
const aspace::acquisition::FileFrameSource& walk() {
  static const aspace::acquisition::FileFrameSource source(
      aspace::acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  return source;
}

struct ServingThread {
  ServingThread(StateServer& server, const StateCache& cache)
      : thread([&] {
          while (!stop) server.serve(cache, 20);
        }) {}
  ~ServingThread() {
    stop = true;
    thread.join();
  }
  std::atomic<bool> stop{false};
  std::thread thread;
};
}  // namespace

TEST(StateEndpoint, SnapshotReturnsTheLatestValueOfEverySession) {
  zmq::context_t context(1);
  StateServer server(context, "tcp://127.0.0.1:0");
  StateCache cache;
  for (const std::string session : {"a", "b"}) {
    proto::SessionInfo info = walk().sessionInfo(session, false);
    WireCodec::stamp(info);
    cache.update(Topic::build(TopicKind::Session, session), info.SerializeAsString());
    proto::MarkerFrame frame;
    for (int k = 0; k < 3; ++k) {  // only the last value is kept
      walk().fill(k, 0, frame);
      frame.set_session(session);
      frame.set_sequence(k);
      WireCodec::stamp(frame);
      cache.update(Topic::build(TopicKind::Frames, session), frame.SerializeAsString());
    }
  }
  EXPECT_EQ(cache.size(), 4u);
  ServingThread serving(server, cache);

  StateClient client(context);
  std::vector<Envelope> all;
  ASSERT_EQ(client.fetch(server.endpoint(), "", 2000, all), SnapshotStatus::Ok) << client.lastError();
  ASSERT_EQ(all.size(), 4u);
  int infos = 0;
  for (const auto& e : all) {
    if (auto* f = std::get_if<proto::MarkerFrame>(&e.message)) {
      EXPECT_EQ(f->sequence(), 2u);
      EXPECT_EQ(f->frame(), 2u);
    } else if (auto* i = std::get_if<proto::SessionInfo>(&e.message)) {
      ++infos;
      EXPECT_EQ(i->labels_size(), 41);
    }
  }
  EXPECT_EQ(infos, 2);
  std::vector<Envelope> one;
  ASSERT_EQ(client.fetch(server.endpoint(), "b", 2000, one), SnapshotStatus::Ok);
  ASSERT_EQ(one.size(), 2u);
  for (const auto& e : one) EXPECT_EQ(e.topic.session, "b");

  // A REQ client in any language: send "SNAPSHOT", get one multipart reply.
  zmq::socket_t req(context, zmq::socket_type::req);
  req.set(zmq::sockopt::linger, 0);
  req.connect(server.endpoint());
  req.send(zmq::str_buffer("SNAPSHOT"));
  std::vector<zmq::message_t> reply;
  zmq::message_t part;
  do {
    ASSERT_TRUE(req.recv(part));
    reply.push_back(std::move(part));
  } while (reply.back().more());
  ASSERT_EQ(reply.size(), 2u + 2u * 4u);
  EXPECT_EQ(reply[0].to_string(), "SNAPSHOT");
  EXPECT_EQ(reply[1].to_string(), "4");

  // A bad request is answered with ERROR and counted, and the server keeps serving.
  req.send(zmq::str_buffer("GIMME"));
  ASSERT_TRUE(req.recv(part));
  EXPECT_EQ(part.to_string(), "ERROR");
  while (part.more()) (void)req.recv(part);
  EXPECT_EQ(server.counters().bad_requests, 1u);
  std::vector<Envelope> again;
  EXPECT_EQ(client.fetch(server.endpoint(), "a", 2000, again), SnapshotStatus::Ok);
  EXPECT_EQ(server.counters().snapshots, 4u);
}

TEST(StateEndpoint, AbsentServerTimesOut) {
  zmq::context_t context(1);
  StateClient client(context);
  std::vector<Envelope> out;
  const auto t0 = MonotonicClock::nowNs();
  EXPECT_EQ(client.fetch("tcp://127.0.0.1:1", "", 200, out), SnapshotStatus::Timeout);
  const double ms = (MonotonicClock::nowNs() - t0) / 1e6;
  EXPECT_GE(ms, 190.0);
  EXPECT_LT(ms, 1000.0);
  EXPECT_NE(client.lastError().find("no snapshot from tcp://127.0.0.1:1 within 200 ms"), std::string::npos);
}

TEST(PublisherSubscriber, SlowSubscriberLosesFramesAsCountedGapsAndNeverBlocksThePublisher) {
  zmq::context_t context(1);
  Publisher publisher(context, "tcp://127.0.0.1:0", PublisherOptions{50, 0});
  Subscriber subscriber(context, SubscriberOptions{50});
  subscriber.subscribe(Topic::prefix(TopicKind::Frames, "walk"));
  subscriber.connect(publisher.endpoint());
  const auto until = MonotonicClock::nowNs() + 5'000'000'000;
  while (publisher.counters().subscriptions == 0 && MonotonicClock::nowNs() < until) publisher.pollSubscriptions(20);
  ASSERT_EQ(publisher.counters().subscriptions, 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));

  // The subscriber reads nothing while 100000 frames (~80 MB) go out: far beyond both high-water
  // marks and the loopback socket buffers, however the machine schedules the I/O threads.
  constexpr int kSent = 100000;
  proto::MarkerFrame frame;
  frame.set_session("walk");
  frame.set_epoch(9);
  const auto t0 = MonotonicClock::nowNs();
  for (int k = 0; k < kSent; ++k) {
    walk().fill(k % walk().framesPerPass(), 0, frame);
    frame.set_sequence(k);
    ASSERT_TRUE(publisher.publish(frame));
  }
  const double publish_s = (MonotonicClock::nowNs() - t0) / 1e9;
  EXPECT_LT(publish_s, 5.0) << "publishing must not wait for the subscriber";
  EXPECT_EQ(publisher.counters().sent, std::uint64_t(kSent));
  EXPECT_EQ(publisher.counters().send_failures, 0u);

  SequenceTracker sequences;
  Envelope envelope;
  std::uint64_t received = 0;
  while (subscriber.receive(envelope, 300) == ReceiveStatus::Message) {
    const auto& f = std::get<proto::MarkerFrame>(envelope.message);
    sequences.observe("frames/walk", f.epoch(), f.sequence());
    ++received;
  }
  const SequenceStats* s = sequences.stats("frames/walk");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->first_sequence, 0u);
  EXPECT_LT(received, std::uint64_t(kSent));
  EXPECT_GT(s->lost, 0u);
  EXPECT_GE(s->gaps, 1u);
  // Every sequence number up to the last one received is either received or counted lost.
  EXPECT_EQ(s->received + s->lost, s->last_sequence - s->first_sequence + 1);
  EXPECT_EQ(subscriber.counters().garbage, 0u);
}
}  // namespace ASPACE_TEST_FILE
