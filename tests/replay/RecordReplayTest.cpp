// End to end with the real binary: `aspace capture` publishes real recordings, `aspace record`
// writes them, `aspace sessions info` describes them, `aspace replay` republishes them into a
// second recorder. Frames are compared bit for bit with what FileFrameSource produces.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>

#include "ReplayTestSupport.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/stream/MonotonicClock.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::Child;
using testing::ScratchDir;
using testing::dataFile;
using stream::MonotonicClock;

const std::string kGait = "trc/btk/Gait.trc";            // 146 frames at 30 Hz, 33 markers
const std::string kWalk = "trc/opensim/subject01_walk1.trc";  // 76 frames at 30 Hz

struct RecordedFrame {
  std::int64_t receive_ns;
  proto::MarkerFrame frame;
};

std::map<std::string, std::vector<RecordedFrame>> framesOf(const SessionFile& f) {
  std::map<std::string, std::vector<RecordedFrame>> out;
  stream::WireCodec codec;
  stream::Envelope env;
  f.forEach([&](const RecordView& r) {
    std::string_view topic, payload;
    if (r.type == RecordType::Message && SessionFile::splitMessage(r.body, topic, payload) &&
        codec.decode(topic, payload, env) == stream::DecodeStatus::Ok)
      if (auto* m = std::get_if<proto::MarkerFrame>(&env.message)) out[m->session()].push_back({r.receive_ns, *m});
    return true;
  });
  return out;
}

// True when `got` carries exactly the positions, flags and residuals FileFrameSource gives for it.
::testing::AssertionResult sameAsSource(const acquisition::FileFrameSource& source, const proto::MarkerFrame& got) {
  proto::MarkerFrame expected;
  source.fill(static_cast<int>(got.frame()), got.pass(), expected);
  if (got.xyz_size() != expected.xyz_size()) return ::testing::AssertionFailure() << "xyz size " << got.xyz_size();
  for (int i = 0; i < got.xyz_size(); ++i) {
    const float a = got.xyz(i), b = expected.xyz(i);
    if (std::memcmp(&a, &b, 4) != 0)
      return ::testing::AssertionFailure() << "frame " << got.frame() << " xyz[" << i << "] " << a << " != " << b;
  }
  for (int i = 0; i < got.missing_size(); ++i)
    if (got.missing(i) != expected.missing(i) || got.residual(i) != expected.residual(i))
      return ::testing::AssertionFailure() << "frame " << got.frame() << " marker " << i << " flags differ";
  if (got.time_s() != expected.time_s() || got.source_frame() != expected.source_frame())
    return ::testing::AssertionFailure() << "frame " << got.frame() << " time/source frame differ";
  return ::testing::AssertionSuccess();
}

// Records one --max capture of Gait and Walk; stops the recorder with `stop_signal`.
std::string recordCapture(const ScratchDir& dir, const std::string& name, int stop_signal, int* recorder_rc = nullptr,
                          std::string* recorder_log = nullptr) {
  const std::string ep = dir.endpoint(name), out = dir.file(name + ".asr");
  Child recorder({"record", "--from", ep, "--out", out, "--flush-interval", "0.2"}, dir.file(name + "_rec.log"));
  EXPECT_TRUE(testing::waitForFile(out, 32));
  std::string log;
  EXPECT_EQ(testing::runAspace({"capture", dataFile(kGait), dataFile(kWalk), "--session", "gait", "--session", "walk",
                                "--publish", ep, "--no-state", "--max", "--wait-subscriber", "10"},
                               dir.file(name + "_cap.log"), &log),
            0)
      << log;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  recorder.signal(stop_signal);
  const int rc = recorder.wait(10);
  if (recorder_rc) *recorder_rc = rc;
  if (recorder_log) *recorder_log = recorder.output();
  return out;
}

TEST(Record, CapturedSessionsAreRecordedCompletelyAndClosedCleanlyOnSigintAndSigterm) {
  ScratchDir dir("record");
  acquisition::FileFrameSource gait(acquisition::TrcReader::read(dataFile(kGait)));
  acquisition::FileFrameSource walk(acquisition::TrcReader::read(dataFile(kWalk)));
  for (int sig : {SIGINT, SIGTERM}) {
    int rc = -1;
    std::string log;
    const std::string file = recordCapture(dir, "sig" + std::to_string(sig), sig, &rc, &log);
    EXPECT_EQ(rc, 0) << log;
    EXPECT_NE(log.find("closed cleanly"), std::string::npos) << log;
    SessionFile f(file);
    EXPECT_TRUE(f.closedCleanly());
    const auto frames = framesOf(f);
    ASSERT_EQ(frames.at("gait").size(), 146u);
    ASSERT_EQ(frames.at("walk").size(), 76u);
    for (std::size_t k = 0; k < 146; ++k) {
      EXPECT_EQ(frames.at("gait")[k].frame.sequence(), k);
      ASSERT_TRUE(sameAsSource(gait, frames.at("gait")[k].frame));
    }
    for (std::size_t k = 0; k < 76; ++k) ASSERT_TRUE(sameAsSource(walk, frames.at("walk")[k].frame));
    EXPECT_EQ(f.statistics().sessions().at("gait").session_infos, 1u);
    EXPECT_EQ(f.statistics().sessions().at("gait").gaps, 0u);
  }
}

TEST(Record, SessionsInfoReportsCleanAndRecoveredFiles) {
  ScratchDir dir("info");
  const std::string file = recordCapture(dir, "info", SIGINT);
  std::string out;
  ASSERT_EQ(testing::runAspace({"sessions", "info", file, "--json"}, dir.file("info.log"), &out), 0) << out;
  const auto j = nlohmann::json::parse(out.substr(0, out.rfind('}') + 1));
  EXPECT_EQ(j["closed_cleanly"], true);
  EXPECT_EQ(j["frames"], 222);
  ASSERT_EQ(j["sessions"].size(), 2u);
  EXPECT_EQ(j["sessions"][0]["name"], "gait");
  EXPECT_EQ(j["sessions"][0]["frames"], 146);
  EXPECT_EQ(j["sessions"][0]["gaps"], 0);
  EXPECT_EQ(j["sessions"][0]["markers"], 33);
  EXPECT_EQ(j["sessions"][1]["frames"], 76);
  // Cut inside the last record: recovered, one frame fewer, a warning naming the file.
  const std::string bytes = testing::readBytes(file);
  SessionFile clean(file);
  testing::writeBytes(dir.file("cut.asr"), bytes.substr(0, clean.dataEnd() - 100));
  ASSERT_EQ(testing::runAspace({"sessions", "info", dir.file("cut.asr")}, dir.file("info2.log"), &out), 0) << out;
  EXPECT_NE(out.find("recovered (not closed cleanly)"), std::string::npos) << out;
  EXPECT_NE(out.find("warning: " + dir.file("cut.asr")), std::string::npos) << out;
  EXPECT_NE(out.find("torn tail"), std::string::npos) << out;
  EXPECT_NE(out.find("session gait: 145 frames"), std::string::npos) << out;  // Gait is longer: its frame is last
}

TEST(Record, ExistingFileUnwritablePathAndDiskFullExitNonZeroWithoutDamage) {
  ScratchDir dir("errors");
  const std::string file = recordCapture(dir, "keep", SIGINT);
  const std::string before = testing::readBytes(file);
  std::string out;
  EXPECT_EQ(testing::runAspace({"record", "--from", dir.endpoint("x"), "--out", file, "--duration", "0.1"}, dir.file("e1.log"), &out), 1);
  EXPECT_NE(out.find(file + ": file exists; refusing to overwrite it (use --force)"), std::string::npos) << out;
  EXPECT_EQ(testing::readBytes(file), before);
  EXPECT_EQ(testing::runAspace({"record", "--from", dir.endpoint("x"), "--out", dir.file("nodir/x.asr")}, dir.file("e2.log"), &out), 1);
  EXPECT_NE(out.find("cannot create: No such file or directory"), std::string::npos) << out;
  EXPECT_EQ(testing::runAspace({"record", "--from", dir.endpoint("x"), "--out", "/dev/full", "--force"}, dir.file("e3.log"), &out), 1);
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  EXPECT_EQ(testing::runAspace({"sessions", "info", dir.file("e1.log")}, dir.file("e4.log"), &out), 1);
  EXPECT_NE(out.find("not an aspace session file"), std::string::npos) << out;
}

TEST(Record, SessionsFilterRecordsOnlyTheNamedSessions) {
  ScratchDir dir("filter");
  const std::string ep = dir.endpoint("f"), out = dir.file("f.asr");
  Child recorder({"record", "--from", ep, "--out", out, "--sessions", "walk", "--flush-interval", "0.2"}, dir.file("r.log"));
  ASSERT_TRUE(testing::waitForFile(out, 32));
  ASSERT_EQ(testing::runAspace({"capture", dataFile(kGait), dataFile(kWalk), "--session", "walker", "--session", "walk",
                                "--publish", ep, "--no-state", "--max", "--wait-subscriber", "10"},
                               dir.file("c2.log")),
            0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  recorder.signal(SIGINT);
  ASSERT_EQ(recorder.wait(10), 0);
  SessionFile f(out);
  // "walker" shares the prefix "walk": ZeroMQ's prefix match lets it through, the recorder drops it.
  ASSERT_EQ(f.statistics().sessions().size(), 1u);
  EXPECT_EQ(f.statistics().sessions().at("walk").frames, 76u);
  // walker: 146 frames + 1 SessionInfo dropped.
  EXPECT_NE(recorder.output().find("147 of other sessions"), std::string::npos) << recorder.output();
}

TEST(Record, ModelFileIsEmbeddedAndExportedByteForByte) {
  ScratchDir dir("model");
  // The model format belongs to the model stage; the recorder embeds its bytes opaquely, so any
  // real file exercises it.
  const std::string model = dataFile("trc/opensim/walk_free_01.trc");
  const std::string out = dir.file("m.asr");
  std::string log;
  ASSERT_EQ(testing::runAspace({"record", "--from", dir.endpoint("m"), "--out", out, "--model", model, "--duration", "0.2"},
                               dir.file("m.log"), &log), 0) << log;
  ASSERT_EQ(testing::runAspace({"sessions", "info", out}, dir.file("i.log"), &log), 0);
  EXPECT_NE(log.find("attachment: model walk_free_01.trc (101965 bytes)"), std::string::npos) << log;
  ASSERT_EQ(testing::runAspace({"export", out, "--model", dir.file("model.out")}, dir.file("x.log"), &log), 0) << log;
  EXPECT_EQ(testing::readBytes(dir.file("model.out")), testing::readBytes(model));
  EXPECT_EQ(testing::runAspace({"record", "--from", dir.endpoint("m"), "--out", dir.file("n.asr"), "--model", dir.file("none")},
                               dir.file("n.log"), &log), 1);
  EXPECT_NE(log.find("error: " + dir.file("none") + ": no such file"), std::string::npos) << log;
}

TEST(Record, SessionsRepairMakesAKilledRecordingClean) {
  ScratchDir dir("repaircli");
  const std::string file = recordCapture(dir, "r", SIGINT);
  SessionFile clean(file);
  const std::string bytes = testing::readBytes(file);
  testing::writeBytes(dir.file("killed.asr"), bytes.substr(0, clean.dataEnd() - 10));
  std::string log;
  ASSERT_EQ(testing::runAspace({"sessions", "repair", dir.file("killed.asr")}, dir.file("rep.log"), &log), 0) << log;
  EXPECT_NE(log.find("repaired"), std::string::npos) << log;
  SessionFile f(dir.file("killed.asr"));
  EXPECT_TRUE(f.closedCleanly());
  EXPECT_EQ(f.statistics().totalFrames(), 221u);
  EXPECT_EQ(f.verify(), 0u);
}

// The crash-safety contract: kill -9 the recorder at random moments of a live 30 Hz session.
// Every frame published more than the flush interval before the kill must be in the recovered
// file, contiguous, and bit-identical to what the publisher sent.
TEST(Record, SigkillAtRandomMomentsLosesAtMostTheFlushInterval) {
  ScratchDir dir("sigkill");
  const std::string ep = dir.endpoint("live");
  acquisition::FileFrameSource gait(acquisition::TrcReader::read(dataFile(kGait)));
  acquisition::FileFrameSource walk(acquisition::TrcReader::read(dataFile(kWalk)));
  Child capture({"capture", dataFile(kGait), dataFile(kWalk), dataFile(kGait), "--session", "gait", "--session", "walk",
                 "--session", "gait2", "--publish", ep, "--no-state", "--loop", "--quiet"},
                dir.file("capture.log"));
  constexpr double kInterval = 0.25;
  constexpr std::int64_t kIntervalNs = 250'000'000;
  constexpr double kPeriodNs = 1e9 / 30.0;
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> delay_ms(350, 1300);
  // A process start as this machine does it now (a sanitizer build under load takes ~0.5 s to reach
  // main): part of the time a recorder needs before anything of it can be on disk.
  std::int64_t start_ns = 0;
  for (int k = 0; k < 2; ++k) {
    const std::int64_t t0 = MonotonicClock::nowNs();
    ASSERT_EQ(testing::runAspace({"record", "--help"}, dir.file("help.log")), 0);
    start_ns = std::max(start_ns, MonotonicClock::nowNs() - t0);
  }
  int trials = 0, with_frames = 0;
  std::uint64_t recovered_total = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const std::string out = dir.file("kill" + std::to_string(trial) + ".asr");
    const std::int64_t started = MonotonicClock::nowNs();
    Child recorder({"record", "--from", ep, "--out", out, "--flush-interval", std::to_string(kInterval), "--quiet"},
                   dir.file("kill.log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    const std::int64_t kill_ns = MonotonicClock::nowNs();
    recorder.signal(SIGKILL);
    ASSERT_EQ(recorder.wait(10), 128 + SIGKILL);
    ++trials;
    if (!std::filesystem::exists(out)) {
      // No file at all only when the recorder was killed before a process start completes here
      // (a sanitizer build under load has been seen to take longer than the shortest delay).
      EXPECT_LT(kill_ns - started, 2 * start_ns + 100'000'000)
          << "trial " << trial << ": no file (a process start takes " << start_ns / 1'000'000 << " ms here)";
      continue;
    }
    SessionFile f(out);  // must open: the header is written before anything else
    EXPECT_FALSE(f.closedCleanly());
    EXPECT_EQ(f.corruptRecords(), 0u) << out;
    const auto frames = framesOf(f);
    if (frames.empty()) {
      // Nothing recovered is only acceptable when the recorder had not been up for an interval
      // plus ZeroMQ's connect time (reconnect interval 100 ms) after its start.
      EXPECT_LT(kill_ns - started, kIntervalNs + 300'000'000 + 2 * start_ns)
          << "trial " << trial << ": nothing recovered (a process start takes " << start_ns / 1'000'000 << " ms here)";
      continue;
    }
    ++with_frames;
    for (const auto& [session, list] : frames) {
      const auto& source = session == "walk" ? walk : gait;
      double t0 = 1e300;  // capture's schedule start, from the frames: capture_ns >= t0 + seq * period
      for (std::size_t i = 0; i < list.size(); ++i) {
        const auto& fr = list[i].frame;
        ASSERT_TRUE(sameAsSource(source, fr)) << "trial " << trial << " " << session;
        if (i > 0) ASSERT_EQ(fr.sequence(), list[i - 1].frame.sequence() + 1) << "trial " << trial << ": hole in " << session;
        t0 = std::min(t0, static_cast<double>(fr.capture_ns()) - static_cast<double>(fr.sequence()) * kPeriodNs);
      }
      // The first frame not recovered was released at or after t0 + (last + 1) * period; it must
      // be younger than the flush interval at the kill, plus 1 ms for the t0 estimate and 100 ms for
      // the flush thread's and ZeroMQ's wake-ups on a loaded machine (seen: 26 ms late at load 8).
      const double next_release = t0 + static_cast<double>(list.back().frame.sequence() + 1) * kPeriodNs;
      EXPECT_GE(next_release, static_cast<double>(kill_ns - kIntervalNs) - 101e6)
          << "trial " << trial << " " << session << ": lost frames published "
          << (kill_ns - next_release) * 1e-6 << " ms before the kill";
      recovered_total += list.size();
    }
  }
  capture.signal(SIGINT);
  EXPECT_EQ(capture.wait(10), 0);
  EXPECT_EQ(trials, 24);
  // Every trial without frames was checked above against the start-up bound; this only keeps the
  // test from passing with (almost) nothing recovered. How many land after the bound follows the load.
  EXPECT_GE(with_frames, trials / 2);
  std::cerr << "sigkill: " << trials << " kills, " << with_frames << " with frames, " << recovered_total
            << " frames recovered\n";
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
