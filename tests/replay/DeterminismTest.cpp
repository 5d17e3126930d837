// The replay contract: a live session (real `aspace capture` -> real `aspace online` with a model
// trained by `aspace evaluate --train`) is recorded with its outputs and its model; replaying the
// recording through a fresh `aspace online` using the model extracted from the recording gives
// the same phase states and phase events — same frames, same values, bit for bit — at speed 1,
// speed 3 and --max.
#include <gtest/gtest.h>

#include "ReplayTestSupport.h"
#include "aspace/replay/SessionFile.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::Child;
using testing::ScratchDir;
using testing::dataFile;

struct Outputs {
  std::vector<proto::PhaseState> states;
  std::vector<proto::PhaseEvent> events;
  std::vector<std::pair<std::int64_t, std::uint64_t>> frames;  // receive ns, sequence
};

Outputs outputsOf(const std::string& path) {
  Outputs out;
  SessionFile f(path);
  stream::WireCodec codec;
  stream::Envelope env;
  f.forEach([&](const RecordView& r) {
    std::string_view topic, payload;
    if (r.type != RecordType::Message || !SessionFile::splitMessage(r.body, topic, payload) ||
        codec.decode(topic, payload, env) != stream::DecodeStatus::Ok)
      return true;
    if (auto* s = std::get_if<proto::PhaseState>(&env.message)) out.states.push_back(*s);
    if (auto* e = std::get_if<proto::PhaseEvent>(&env.message)) out.events.push_back(*e);
    if (auto* m = std::get_if<proto::MarkerFrame>(&env.message)) out.frames.emplace_back(r.receive_ns, m->sequence());
    return true;
  });
  return out;
}

// Everything the online stage computed; run-specific clocks and epochs cleared.
template <class M>
std::string computed(M m) {
  m.clear_epoch();
  m.clear_latency();
  return m.SerializeAsString();
}

bool waitForText(const Child& c, const std::string& text, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (c.output().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(Determinism, ReplayThroughOnlineReproducesRecordedPhaseEventsBitExactlyAtAnySpeed) {
  ScratchDir dir("determinism");
  const std::string cmu = dataFile("amc/cmu/");
  const std::string model = dir.file("m07.aspace");
  std::vector<std::string> train = {"evaluate", cmu + "35_01.amc", "--json", "--save-model", model, "--train"};
  for (int i = 1; i <= 6; ++i) train.push_back(cmu + "07_0" + std::to_string(i) + ".amc");
  std::string log;
  ASSERT_EQ(testing::runAspace(train, dir.file("train.log"), &log, 120), 0) << log;

  // Live: capture loops subject 35 at twice real time; the recorder is up first, the online stage
  // joins later, so every frame the online stage saw is in the recording.
  const std::string cap = dir.endpoint("cap"), onl = dir.endpoint("onl"), live = dir.file("live.asr");
  Child capture({"capture", cmu + "35_01.amc", "--session", "s35", "--publish", cap, "--no-state", "--loop", "--speed", "2",
                 "--quiet"},
                dir.file("cap.log"));
  Child recorder({"record", "--from", cap, onl, "--out", live, "--model", model, "--flush-interval", "0.2", "--quiet"},
                 dir.file("rec.log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Child online({"online", "--model", model, "--frames", cap, "--frames-state", "-", "--publish", onl, "--state", "-"},
               dir.file("onl.log"));
  ASSERT_TRUE(waitForText(online, "publishing on", 20)) << online.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(4500));  // ~1 s to the first SessionInfo, then ~3 passes
  capture.signal(SIGINT);
  ASSERT_EQ(capture.wait(10), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // the online stage's last outputs
  recorder.signal(SIGINT);
  ASSERT_EQ(recorder.wait(10), 0);
  online.signal(SIGINT);
  ASSERT_EQ(online.wait(10), 0);

  const Outputs recorded = outputsOf(live);
  ASSERT_GT(recorded.states.size(), 150u);
  ASSERT_GE(recorded.events.size(), 10u);
  ASSERT_EQ(recorded.states.front().sequence(), 0u);  // the recorder saw the online stage's first output
  // The online stage processed every frame from its first one on: one state per frame.
  const std::uint64_t first = recorded.states.front().frame_sequence();
  std::size_t start_index = 0;
  while (recorded.frames[start_index].second != first) ++start_index;
  ASSERT_GT(start_index, 0u);
  EXPECT_EQ(recorded.states.size(), recorded.frames.size() - start_index);
  std::size_t strides = 0;
  for (const auto& e : recorded.events) strides += e.has_stride();
  EXPECT_GE(strides, 3u);

  // Replay from the frame the live online stage started on (5 ms before it was received).
  const double start_s = (recorded.frames[start_index].first - recorded.frames[0].first - 5'000'000) * 1e-9;
  const std::string extracted = dir.file("extracted.aspace");
  ASSERT_EQ(testing::runAspace({"export", live, "--model", extracted}, dir.file("x.log"), &log), 0) << log;
  ASSERT_EQ(testing::readBytes(extracted), testing::readBytes(model));

  for (const std::vector<std::string>& pace : {std::vector<std::string>{"--speed", "1"}, {"--speed", "3"}, {"--max"}}) {
    const std::string tag = pace[0] == "--max" ? "max" : "speed" + pace[1];
    const std::string rep = dir.endpoint("rep" + tag), onl2 = dir.endpoint("onl" + tag), again = dir.file(tag + ".asr");
    Child online2({"online", "--model", extracted, "--frames", rep, "--frames-state", "-", "--publish", onl2, "--state", "-"},
                  dir.file(tag + "_onl.log"));
    ASSERT_TRUE(waitForText(online2, "publishing on", 20)) << online2.output();
    Child recorder2({"record", "--from", onl2, "--out", again, "--flush-interval", "0.2", "--quiet"}, dir.file(tag + "_rec.log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    std::vector<std::string> args = {"replay", live, "--publish", rep, "--start", std::to_string(start_s), "--wait-subscriber", "10"};
    args.insert(args.end(), pace.begin(), pace.end());
    ASSERT_EQ(testing::runAspace(args, dir.file(tag + "_rep.log"), &log, 60), 0) << log;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    recorder2.signal(SIGINT);
    ASSERT_EQ(recorder2.wait(10), 0);
    online2.signal(SIGINT);
    ASSERT_EQ(online2.wait(10), 0);

    const Outputs replayed = outputsOf(again);
    ASSERT_EQ(replayed.states.size(), recorded.states.size()) << tag;
    for (std::size_t i = 0; i < recorded.states.size(); ++i)
      ASSERT_EQ(computed(replayed.states[i]), computed(recorded.states[i])) << tag << " phase state " << i;
    ASSERT_EQ(replayed.events.size(), recorded.events.size()) << tag;
    for (std::size_t i = 0; i < recorded.events.size(); ++i)
      ASSERT_EQ(computed(replayed.events[i]), computed(recorded.events[i])) << tag << " event " << i;
    std::cerr << "determinism " << tag << ": " << replayed.states.size() << " phase states and " << replayed.events.size()
              << " events (" << strides << " strides) identical\n";
  }
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
