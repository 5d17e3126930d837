// Campaign, wire (docs/hardening.md): hostile publishers and subscribers against the real
// `aspace online` and `aspace capture` processes over TCP loopback. Garbage frames, 100 MB payloads
// and subscriptions, floods of distinct subscriptions, wrong marker counts, NaN/inf coordinates,
// wrong schemas, topic/session mismatches, 20 k sessions, forged sequence numbers and two captures
// publishing one session: each is counted where docs/wire.md says, never fatal, and the peak RSS
// of the process under attack stays within the stated bound.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>
#include <set>
#include <zmq.hpp>

#include "Campaign.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/Subscriber.h"
#include "stream/OnlineFixture.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using nlohmann::json;
using namespace aspace;
using namespace aspace::harden;

namespace {

const std::string kBinary = ASPACE_BINARY;
constexpr long kOnlineRssKb = 150 * 1024;   // stated in docs/hardening.md
constexpr long kCaptureRssKb = 100 * 1024;

std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }


/// The real online stage on loopback, fed by a publisher the test controls.
struct Stage {
  int frames_port = freePortPair(), publish_port = freePortPair();
  std::unique_ptr<ChildProcess> process;
  zmq::context_t context{1};
  std::unique_ptr<stream::Publisher> feed;  // the "capture": raw XPUB, anything can be sent on it

  explicit Stage(std::vector<std::string> extra = {}, bool own_feed = true) {
    const std::string model = aspace::test::subject07Model();
    EXPECT_FALSE(model.empty());
    if (own_feed) feed = std::make_unique<stream::Publisher>(context, ep(frames_port));
    std::vector<std::string> argv{kBinary, "online", "--model", model, "--frames", ep(frames_port), "--frames-state", "-",
                                  "--publish", ep(publish_port)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    process = std::make_unique<ChildProcess>("online", argv);
    EXPECT_TRUE(process->waitForErr("publishing on", 15000)) << process->err();
    if (feed) {
      EXPECT_GT(feed->pollSubscriptions(5000), 0) << "the stage never subscribed";
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  /// Stops the stage (SIGTERM) and returns its online-stats; `rss_kb` gets its peak RSS.
  json stop(long* rss_kb = nullptr) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let what was sent arrive
    if (rss_kb) *rss_kb = peakRssKb(process->pid());
    process->signal(SIGTERM);
    EXPECT_EQ(process->wait(3000), 0) << process->err();
    return lastJson(process->err(), "online-stats");
  }
};

/// Real frames of CMU subject 35 (the model is of subject 07).
struct Walk {
  acquisition::Recording rec = acquisition::readRecording(aspace::test::kCmu + "35_01.amc");
  acquisition::FileFrameSource source{rec, 30.0};
  proto::SessionInfo info(const std::string& session, std::uint64_t epoch) const {
    auto i = source.sessionInfo(session, false);
    i.set_epoch(epoch);
    return i;
  }
  proto::MarkerFrame frame(int k, const std::string& session, std::uint64_t epoch, std::uint64_t sequence) const {
    proto::MarkerFrame f;
    source.fill(k % source.framesPerPass(), static_cast<std::uint32_t>(k / source.framesPerPass()), f);
    f.set_session(session);
    f.set_epoch(epoch);
    f.set_sequence(sequence);
    return f;
  }
};

/// A hostile subscriber speaking ZMTP 3.0 on a plain TCP socket, keeping nothing of what it sends.
/// (A ZeroMQ SUB cannot play it: it holds its subscriptions in a trie whose teardown recurses once per
/// byte, and sends at most its SNDHWM of them per connection.)
class RawSubscriber {
 public:
  explicit RawSubscriber(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const timeval limit{5, 0};  // a peer that stops reading must fail the test, not hang it
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return;
    unsigned char greeting[64] = {0xFF, 0, 0, 0, 0, 0, 0, 0, 1, 0x7F, 3, 0, 'N', 'U', 'L', 'L'};
    put(greeting, sizeof greeting);
    unsigned char peer[64];
    for (std::size_t got = 0; got < sizeof peer;) {
      const ssize_t r = ::recv(fd_, peer + got, sizeof peer - got, 0);
      if (r <= 0) return;
      got += static_cast<std::size_t>(r);
    }
    const std::string ready("\x05READY\x0BSocket-Type\x00\x00\x00\x03SUB", 25);
    const unsigned char command[2] = {0x04, static_cast<unsigned char>(ready.size())};
    open_ = put(command, 2) && put(ready.data(), ready.size());
    // The publisher's own READY says the handshake succeeded (else the test would prove nothing).
    unsigned char answer[2];
    open_ = open_ && ::recv(fd_, answer, 2, MSG_WAITALL) == 2 && answer[0] == 0x04;
  }
  ~RawSubscriber() { ::close(fd_); }
  /// One subscription of `bytes` bytes, written until the publisher hangs up; returns bytes written.
  std::size_t subscribeHuge(std::size_t bytes) {
    unsigned char head[10] = {0x02};  // a message with an 8-byte length: 0x01 (subscribe), prefix
    const std::uint64_t length = bytes + 1;
    for (int b = 0; b < 8; ++b) head[1 + b] = static_cast<unsigned char>(length >> (8 * (7 - b)));
    head[9] = 0x01;
    std::size_t written = 0;
    if (!put(head, sizeof head)) return 0;
    const std::string chunk(1u << 20, 'f');
    for (std::size_t left = bytes; left > 0; left -= std::min(left, chunk.size())) {
      if (!put(chunk.data(), std::min(left, chunk.size()))) break;
      written += std::min(left, chunk.size());
    }
    return written;
  }
  /// Subscribes to `prefix` (short frame); false once the publisher has hung up.
  bool subscribe(const std::string& prefix) {
    const unsigned char head[3] = {0x00, static_cast<unsigned char>(prefix.size() + 1), 0x01};
    return put(head, 3) && put(prefix.data(), prefix.size());
  }
  bool open() const { return open_; }

 private:
  bool put(const void* data, std::size_t n) {
    const auto* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t w = ::send(fd_, p, n, MSG_NOSIGNAL);
      if (w <= 0) return open_ = false;
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }
  int fd_ = -1;
  bool open_ = false;
};

/// Publishes a copy (publish() stamps the message it is given).
template <class M>
bool send(stream::Publisher& publisher, M message) {
  return publisher.publish(message);
}

void note(const std::string& klass, bool ok, long rss_kb) { Ledger::instance().add(klass, ok ? Outcome::Refused : Outcome::Failed, rss_kb); }

}  // namespace

TEST(WireCampaign, GarbageWrongSchemasAndMismatchedTopicsAreCountedNeverFatal) {
  Stage stage;
  const Walk walk;
  std::mt19937_64 rng(seed() + 3);
  ASSERT_TRUE(send(*stage.feed, walk.info("walk", 7)));
  int garbage = 0, wrong = 0, frames = 0;
  const int n = count(3000, 400);
  for (int k = 0; k < n; ++k) {
    auto f = walk.frame(k, "walk", 7, static_cast<std::uint64_t>(k));
    switch (k % 6) {
      case 0: {  // random bytes on a frames topic
        std::string bytes(rng() % 200, '\0');
        for (char& c : bytes) c = static_cast<char>(rng());
        stage.feed->sendRaw("frames/walk", bytes);
        ++garbage;
        break;
      }
      case 1: {  // one frame, or three, instead of [topic, payload]
        auto& socket = stage.feed->socket();
        if (rng() % 2) {
          socket.send(zmq::str_buffer("frames/walk"), zmq::send_flags::none);
        } else {
          socket.send(zmq::str_buffer("frames/walk"), zmq::send_flags::sndmore);
          socket.send(zmq::str_buffer("x"), zmq::send_flags::sndmore);
          socket.send(zmq::str_buffer("y"), zmq::send_flags::none);
        }
        ++garbage;
        break;
      }
      case 2: {  // another schema major, or none
        if (rng() % 2) f.mutable_schema()->set_major(2);
        else f.clear_schema();
        stage.feed->sendRaw("frames/walk", f.SerializeAsString());
        ++wrong;
        break;
      }
      case 3: {  // topic and payload disagree on the session; or a SessionInfo on a frames topic
        stream::WireCodec::stamp(f);
        if (rng() % 2) {
          f.set_session("other");
          stage.feed->sendRaw("frames/walk", f.SerializeAsString());
        } else {
          auto info = walk.info("other", 7);
          stream::WireCodec::stamp(info);
          stage.feed->sendRaw("frames/walk", info.SerializeAsString());
        }
        ++wrong;
        break;
      }
      default:
        ASSERT_TRUE(stage.feed->publish(f));
        ++frames;
    }
    if (k % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  long rss = 0;
  const json stats = stage.stop(&rss);
  EXPECT_EQ(stats["garbage"].get<int>() + stats["wrong_schema"].get<int>(), garbage + wrong) << stats.dump();
  EXPECT_GE(stats["frames_processed"].get<int>(), frames * 9 / 10) << stats.dump();
  EXPECT_LE(rss, kOnlineRssKb);
  note("wire garbage / wrong schema / mismatch", true, rss);
}

TEST(WireCampaign, WrongMarkerCountsAndNonFiniteCoordinates) {
  Stage stage;
  const Walk walk;
  stream::Subscriber listener(stage.context);
  listener.subscribe("phase/");
  listener.connect(ep(stage.publish_port));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(send(*stage.feed, walk.info("walk", 7)));
  int wrong_count = 0;
  const int n = count(600, 200);
  for (int k = 0; k < n; ++k) {
    auto f = walk.frame(k, "walk", 7, static_cast<std::uint64_t>(k));
    if (k % 10 == 3) {
      f.mutable_xyz()->RemoveLast();  // a coordinate short of the labels
      ++wrong_count;
    } else if (k % 10 == 6) {
      f.set_xyz(0, NAN);
      f.set_xyz(4, INFINITY);
      f.set_xyz(8, -INFINITY);
      f.set_xyz(9, 1e30f);
    }
    ASSERT_TRUE(stage.feed->publish(f));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // Every phase state published is a number a subscriber can use.
  stream::Envelope env;
  int states = 0;
  while (listener.receive(env, 500) == stream::ReceiveStatus::Message) {
    const auto& p = std::get<proto::PhaseState>(env.message);
    ++states;
    EXPECT_TRUE(p.phase() >= 0 && p.phase() < 1) << p.phase();
    EXPECT_TRUE(std::isfinite(p.confidence()) && std::isfinite(p.phase_rate_hz())) << p.ShortDebugString();
  }
  long rss = 0;
  const json stats = stage.stop(&rss);
  EXPECT_EQ(stats["frames_unusable"], wrong_count) << stats.dump();
  EXPECT_EQ(stats["frames_processed"], n - wrong_count) << stats.dump();
  EXPECT_EQ(states, n - wrong_count);
  EXPECT_LE(rss, kOnlineRssKb);
  note("wire marker counts / non-finite", states == n - wrong_count, rss);
}

TEST(WireCampaign, ForgedSequenceNumbersNeverMoveTheBaseline) {
  // Before: one frame with the real epoch and sequence 2^64 - 2 made every later genuine frame
  // stale, and frames_lost read 18446744073709551453 in every PhaseState.
  Stage stage;
  const Walk walk;
  stream::Subscriber listener(stage.context);
  listener.subscribe("phase/");
  listener.connect(ep(stage.publish_port));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(send(*stage.feed, walk.info("walk", 7)));
  const int n = count(400, 150);
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(send(*stage.feed, walk.frame(k, "walk", 7, k)));
    if (k == 50 || k == 51 || k == 90)  // forged: far ahead, and far behind
      ASSERT_TRUE(send(*stage.feed, 
          walk.frame(k, "walk", 7, k == 90 ? (1ull << 63) : ~0ull - 1)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::uint64_t max_lost = 0;
  int states = 0;
  stream::Envelope env;
  while (listener.receive(env, 500) == stream::ReceiveStatus::Message) {
    max_lost = std::max(max_lost, std::get<proto::PhaseState>(env.message).frames_lost());
    ++states;
  }
  long rss = 0;
  const json stats = stage.stop(&rss);
  EXPECT_EQ(stats["frames_suspect"], 3) << stats.dump();
  EXPECT_EQ(stats["frames_lost"], 0) << stats.dump();
  EXPECT_EQ(stats["frames_stale"], 0) << stats.dump();
  EXPECT_EQ(stats["frames_processed"], n) << stats.dump();
  EXPECT_EQ(max_lost, 0u);
  EXPECT_EQ(states, n);
  note("wire forged sequence numbers", states == n, rss);
}

TEST(WireCampaign, HundredMegabytePayloadsAndSubscriptionsAreCutOff) {
  // Before: one 20 MB subscription took capture from 11 MB to 2 GB of RSS.
  const int cap = freePortPair();
  ChildProcess capture("capture", {kBinary, "capture", aspace::test::kCmu + "35_01.amc", "--publish", ep(cap), "--loop",
                                   "--quiet"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  zmq::context_t context(1);
  const std::size_t huge = std::size_t(full() ? 100 : 20) << 20;
  {
    RawSubscriber hostile(cap);
    ASSERT_TRUE(hostile.open());
    // 100 MB in full, 20 MB (the adversarial run's size) in CI: the limit is 256 bytes either way.
    EXPECT_LT(hostile.subscribeHuge(huge), huge) << "the capture read a " << (huge >> 20) << " MB subscription";
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // The capture still serves an honest subscriber.
  stream::Subscriber honest(context);
  honest.subscribe("frames/");
  honest.connect(ep(cap));
  stream::Envelope env;
  EXPECT_EQ(honest.receive(env, 3000), stream::ReceiveStatus::Message);
  const long capture_rss = peakRssKb(capture.pid());
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(3000), 0) << capture.err();
  EXPECT_LE(capture_rss, kCaptureRssKb);
  note("wire oversized subscription", capture_rss <= kCaptureRssKb, capture_rss);

  // An oversized payload (100 MB in full) into the online stage: its SUB drops that connection, frames after it go on.
  Stage stage;
  const Walk walk;
  ASSERT_TRUE(send(*stage.feed, walk.info("walk", 7)));
  for (int k = 0; k < 60; ++k) {
    ASSERT_TRUE(send(*stage.feed, walk.frame(k, "walk", 7, k)));
    if (k == 20) stage.feed->sendRaw("frames/walk", std::string(huge, '\x7f'));
    std::this_thread::sleep_for(std::chrono::milliseconds(k == 20 ? 400 : 5));  // the stage reconnects
  }
  long rss = 0;
  const json stats = stage.stop(&rss);
  EXPECT_GT(stats["frames_processed"].get<int>(), 40) << stats.dump();
  EXPECT_LE(rss, kOnlineRssKb);
  note("wire oversized payload", rss <= kOnlineRssKb, rss);
}

TEST(WireCampaign, FloodsOfDistinctSubscriptionsAreBounded) {
  // Before: 200 k distinct subscriptions took the online stage to 2 GB; then, with a cap on the
  // distinct subscriptions the application had seen, to 331 MB, and every peer was dropped: ZeroMQ
  // had stored the whole flood before the first notice reached the application. Now the flooding
  // peer alone is cut once it has sent its byte budget (PeerGuard), and comes back round after round.
  Stage stage;
  const Walk walk;
  // An honest subscriber, connected before the flood, is served all along and loses nothing.
  stream::Subscriber honest(stage.context);
  honest.subscribe("phase/");
  honest.connect(ep(stage.publish_port));
  ASSERT_TRUE(send(*stage.feed, walk.info("walk", 7)));
  stream::Envelope env;
  int k = 0;
  bool joined = false;
  for (; k < 150 && !joined; ++k) {
    ASSERT_TRUE(send(*stage.feed, walk.frame(k, "walk", 7, k)));
    joined = honest.receive(env, 20) == stream::ReceiveStatus::Message;
  }
  ASSERT_TRUE(joined) << stage.process->err();
  while (honest.receive(env, 100) == stream::ReceiveStatus::Message) {
  }
  int sent_frames = 0, received = 0;
  auto feed = [&] {
    ASSERT_TRUE(send(*stage.feed, walk.frame(k, "walk", 7, k)));
    ++k;
    ++sent_frames;
    while (honest.receive(env, 0) == stream::ReceiveStatus::Message) ++received;
  };
  const int n = count(200000, 40000);
  int sent = 0, rounds = 0;
  for (; sent < n && rounds < 400; ++rounds) {  // the stage cuts the flooding peer: it comes back
    RawSubscriber hostile(stage.publish_port);
    for (; sent < n; ++sent) {
      char prefix[80];
      std::snprintf(prefix, sizeof prefix, "phase/%08d-%052d", sent, sent);
      if (!hostile.subscribe(prefix)) break;
      if (sent % 2000 == 0) feed();
    }
    feed();
  }
  EXPECT_EQ(sent, n);
  // Many peers at once, each within its own budget (700 prefixes, 50 kB), 14 of them 700 kB together:
  // beyond the budget of all peers (512 KiB), while the prefixes, 9800, stay below the distinct
  // cap (16384) even before any peer is cut, so what acts is the guard, not the backstop.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  {
    std::vector<std::unique_ptr<RawSubscriber>> crowd;
    for (int p = 0; p < 14; ++p) {
      crowd.push_back(std::make_unique<RawSubscriber>(stage.publish_port));
      for (int i = 0; i < 700; ++i) {
        char prefix[80];
        std::snprintf(prefix, sizeof prefix, "phase/%04d-%08d-%052d", p, i, i);
        if (!crowd.back()->subscribe(prefix)) break;
      }
      feed();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (int i = 0; i < 10; ++i) {
    feed();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The stage works through the flood's backlog on its own thread: what it owes comes late, not lost.
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
       received < sent_frames && std::chrono::steady_clock::now() < until;)
    if (honest.receive(env, 200) == stream::ReceiveStatus::Message) ++received;
  const long flooded_rss = peakRssKb(stage.process->pid());
  long rss = 0;
  const json stats = stage.stop(&rss);
  EXPECT_EQ(received, sent_frames) << "the honest subscriber lost phase states during the flood: " << stats.dump() << stage.process->err().substr(0, 3000);
  // Each cut peer had sent at most its budget and what arrived in one check interval.
  EXPECT_GE(stats["peers_cut"].get<int>(), rounds) << "the flooding peer of every round but the last, and some of the crowd: " << stats.dump();
  EXPECT_EQ(stats["peer_drops"].get<int>(), 0) << "every peer was dropped, the honest one too: " << stats.dump();
  EXPECT_LE(stats["subscriptions"].get<int>(), 16384) << stats.dump();
  EXPECT_NE(stage.process->err().find("publisher: cut peer 127.0.0.1:"), std::string::npos) << stage.process->err();
  std::fprintf(stderr, "distinct subscriptions %d in %d rounds: %d peers cut, peak RSS %.1f MB\n", n, rounds,
               stats["peers_cut"].get<int>(), double(rss) / 1024);
  EXPECT_LE(flooded_rss, kOnlineRssKb);
  EXPECT_LE(rss, kOnlineRssKb);
  note("wire distinct subscriptions", rss <= kOnlineRssKb, rss);
}

TEST(WireCampaign, TwentyThousandSessionsAreCappedAndExpire) {
  // Before: sessions never expired (17 kB each; 20 k held).
  Stage stage({"--max-sessions", "1000", "--session-idle", "1"});
  const Walk walk;
  const int n = count(20000, 5000);
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(send(*stage.feed, walk.info("s" + std::to_string(i), 7)));
    if (i % 200 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Idle for longer than --session-idle and the stage's sweep interval (1 s).
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  long rss = 0;
  const json stats = stage.stop(&rss);
  EXPECT_EQ(stats["sessions"].get<int>() + stats["sessions_refused"].get<int>(), n) << stats.dump();
  // Sessions that expire while the rest are still being sent make room (a loaded machine sends
  // slowly): most are refused all the same.
  EXPECT_GE(stats["sessions_refused"].get<int>(), n / 2) << stats.dump();
  EXPECT_EQ(stats["sessions_active"], 0) << "idle sessions expire: " << stats.dump();
  EXPECT_EQ(stats["sessions_expired"], stats["sessions"]) << stats.dump();
  EXPECT_NE(stage.process->err().find("session cap reached (1000 sessions"), std::string::npos);
  EXPECT_NE(stage.process->err().find("expired: no frame or SessionInfo for 1 s"), std::string::npos);
  EXPECT_LE(rss, kOnlineRssKb);
  note("wire 20k sessions", rss <= kOnlineRssKb, rss);
}

TEST(WireCampaign, TwoCapturesOfOneSessionAreReportedNotAbsorbedAsRestarts) {
  // Before: two captures publishing one session gave 418 restarts in 7 s, no strides, nothing said.
  const int a = freePortPair(), b = freePortPair();
  Stage stage({"--frames", ep(a), "--frames", ep(b)}, false);
  stream::Subscriber events(stage.context);
  events.subscribe("events/");
  events.connect(ep(stage.publish_port));
  std::vector<std::string> common{"--session", "walk", "--loop", "--speed", "4", "--quiet"};
  std::vector<std::string> first{kBinary, "capture", aspace::test::kCmu + "35_01.amc", "--publish", ep(a)};
  std::vector<std::string> second{kBinary, "capture", aspace::test::kCmu + "35_01.amc", "--publish", ep(b)};
  first.insert(first.end(), common.begin(), common.end());
  second.insert(second.end(), common.begin(), common.end());
  ChildProcess one("capture1", first);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ChildProcess two("capture2", second);
  std::string reason;
  int strides = 0;
  stream::Envelope env;
  // Until the conflict is reported and strides of the first capture keep coming (at --speed 4 a
  // stride takes about 0.3 s) for at least 2 s of the rival's frames; 8 s in the full form.
  const auto started = std::chrono::steady_clock::now();
  const auto until = started + std::chrono::seconds(full() ? 8 : 6);
  while (std::chrono::steady_clock::now() < until &&
         (full() || reason.empty() || strides < 3 || std::chrono::steady_clock::now() < started + std::chrono::seconds(2)))
    if (events.receive(env, 100) == stream::ReceiveStatus::Message) {
      const auto& e = std::get<proto::PhaseEvent>(env.message);
      if (e.has_tracking() && e.tracking().reason().find("two publishers") != std::string::npos) reason = e.tracking().reason();
      if (e.has_stride()) ++strides;
    }
  long rss = 0;
  const json stats = stage.stop(&rss);
  one.signal(SIGTERM);
  two.signal(SIGTERM);
  EXPECT_EQ(one.wait(2000), 0);
  EXPECT_EQ(two.wait(2000), 0);
  EXPECT_EQ(stats["publisher_conflicts"], 1) << stats.dump();
  EXPECT_LE(stats["capture_restarts"].get<int>(), 1) << stats.dump();
  EXPECT_GT(stats["frames_rival"].get<int>(), 100) << stats.dump();
  EXPECT_FALSE(reason.empty()) << "no tracking event said so";
  EXPECT_NE(stage.process->err().find("two publishers of session walk"), std::string::npos) << stage.process->err();
  EXPECT_GE(strides, 3) << "the first capture is still tracked";
  EXPECT_LE(rss, kOnlineRssKb);
  note("wire two publishers of one session", !reason.empty() && strides >= 3, rss);
}
}  // namespace ASPACE_TEST_FILE
