// `aspace export`: a recorded session (real C3D captured live, with stride-start and key-frame
// events published on the bus) written as C3D, read back by the project's reader (identical
// samples, events at the recorded times) and checked by an independent Python struct reader;
// tidy CSV files with exact values.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ReplayTestSupport.h"
#include "ScriptedSession.h"
#include "common/PyC3d.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/replay/Exporter.h"
#include "aspace/replay/SessionExporter.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/stream/Publisher.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::Child;
using testing::ScratchDir;
using testing::dataFile;

// PiG_Motion-FlatFoot-Full.c3d: 315 frames at 100 Hz from frame 148, 4 right foot strikes.
const std::string kPig = "c3d/btk/PiG_Motion-FlatFoot-Full.c3d";

class Export : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("export");
    original_ = new acquisition::Recording(acquisition::C3dReader::read(dataFile(kPig)));
    const std::string capture_ep = dir_->endpoint("cap"), events_ep = dir_->endpoint("ev");
    file_ = dir_->file("pig.asr");
    Child recorder({"record", "--from", capture_ep, events_ep, "--out", file_, "--flush-interval", "0.2", "--quiet"},
                   dir_->file("rec.log"));
    testing::waitForFile(file_, 32);
    EXPECT_EQ(testing::runAspace({"capture", dataFile(kPig), "--session", "pig", "--publish", capture_ep, "--no-state",
                                  "--max", "--wait-subscriber", "10", "--quiet"},
                                 dir_->file("cap.log")),
              0);
    // Stand-in for the online stage, as wire 1.3 sends it: a measured stride between consecutive
    // right foot strikes of the file (StrideCompleted at the strike that ends it, the first flagged
    // as the first after acquisition) and a key-frame at each left foot strike, each detected on
    // the first 30 Hz frame at or after it.
    zmq::context_t context(1);
    stream::Publisher events(context, events_ep);
    for (int i = 0; i < 200 && events.counters().subscriptions == 0; ++i) events.pollSubscriptions(20);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double start = original_->timeOfRow(0);
    std::uint64_t sequence = 0;
    std::uint32_t keyframe = 0;
    std::vector<double> right;
    auto event = [&](double t) {
      proto::PhaseEvent pe;
      pe.set_session("pig");
      pe.set_sequence(sequence++);
      const auto frame = static_cast<std::uint32_t>(std::ceil((t - start) * 30.0 - 1e-9));
      pe.set_frame(frame);
      pe.set_frame_sequence(frame);  // capture numbers a single pass's frames from 0
      pe.set_time_s(t);
      return pe;
    };
    // The file lists its events by kind and foot, not by time; the stand-in sends them in time order.
    std::vector<acquisition::RecordingEvent> in_time = original_->events;
    std::stable_sort(in_time.begin(), in_time.end(), [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
    for (const auto& e : in_time) {
      if (e.label != "Foot Strike" || (e.context != "Right" && e.context != "Left")) continue;
      if (e.context == "Right") {
        if (!right.empty()) {
          proto::PhaseEvent pe = event(e.time_s);
          auto* k = pe.mutable_stride();
          k->set_stride(static_cast<std::uint32_t>(right.size()));
          k->set_start_time_s(right.back());
          k->set_duration_s(e.time_s - right.back());
          k->set_cadence_steps_per_min(120.0 / k->duration_s());
          k->set_first_after_acquisition(right.size() == 1);
          events.publish(pe);
        }
        right.push_back(e.time_s);
        expected_.push_back({"Stride Start", "Right", e.time_s - start, "", ""});
      } else {
        proto::PhaseEvent pe = event(e.time_s);
        pe.mutable_keyframe()->set_index(keyframe++);
        pe.mutable_keyframe()->set_time_s(e.time_s);
        expected_.push_back({"Keyframe " + std::to_string(keyframe), "General", e.time_s - start, "", ""});
        events.publish(pe);
      }
    }
    std::stable_sort(expected_.begin(), expected_.end(), [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    recorder.signal(SIGINT);
    EXPECT_EQ(recorder.wait(10), 0);
  }
  static void TearDownTestSuite() {
    delete original_;
    delete dir_;
  }
  static ScratchDir* dir_;
  static acquisition::Recording* original_;
  static std::string file_;
  static std::vector<acquisition::RecordingEvent> expected_;
};
ScratchDir* Export::dir_ = nullptr;
acquisition::Recording* Export::original_ = nullptr;
std::string Export::file_;
std::vector<acquisition::RecordingEvent> Export::expected_;

/// The file's right foot strikes in time order (it lists its events by kind and foot).
std::vector<double> rightStrikes(const acquisition::Recording& r) {
  std::vector<double> out;
  for (const auto& e : r.events)
    if (e.label == "Foot Strike" && e.context == "Right") out.push_back(e.time_s);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<proto::MarkerFrame> recordedFrames(const SessionFile& f) {
  std::vector<proto::MarkerFrame> out;
  stream::WireCodec codec;
  stream::Envelope env;
  f.forEach([&](const RecordView& r) {
    std::string_view topic, payload;
    if (SessionFile::splitMessage(r.body, topic, payload) && codec.decode(topic, payload, env) == stream::DecodeStatus::Ok)
      if (auto* m = std::get_if<proto::MarkerFrame>(&env.message)) out.push_back(*m);
    return true;
  });
  return out;
}

TEST_F(Export, C3dReadsBackIdenticallyWithTheProjectsReader) {
  const std::string out = dir_->file("pig.c3d");
  std::string log;
  ASSERT_EQ(testing::runAspace({"export", file_, "--c3d", out}, dir_->file("exp.log"), &log), 0) << log;
  SessionFile f(file_);
  const auto frames = recordedFrames(f);
  ASSERT_EQ(frames.size(), 95u);  // 3.14 s at 30 Hz: floor(314/100*30)+1
  const auto back = acquisition::C3dReader::read(out);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  EXPECT_EQ(back.processor, "intel");
  EXPECT_EQ(back.storage, "float");
  EXPECT_EQ(back.units, "m");
  EXPECT_EQ(back.rate(), 30.0);
  EXPECT_EQ(back.first_frame, 1);
  ASSERT_EQ(back.frameCount(), 95);
  ASSERT_EQ(back.markers.labels, original_->markers.labels);
  const int markers = back.markers.markerCount();
  std::size_t valid = 0;
  for (int k = 0; k < 95; ++k) {
    for (int m = 0; m < markers; ++m) {
      const bool missing = frames[k].missing(m);
      ASSERT_EQ(back.markers.isMissing(k, m), missing) << k << " " << m;
      if (missing) continue;
      ++valid;
      for (int c = 0; c < 3; ++c)  // float in, float stored, metres: bit-identical
        ASSERT_EQ(back.markers.positions(k, 3 * m + c), static_cast<double>(frames[k].xyz(3 * m + c))) << k << " " << m;
      // Residuals are stored in whole millimetres (POINT:SCALE -0.001).
      ASSERT_NEAR(back.markers.residual(k, m), frames[k].residual(m), 0.0005 + 1e-7) << k << " " << m;
    }
  }
  EXPECT_GT(valid, 95u * 100u);
  EXPECT_EQ(back.declared_up_axis, 'z') << "POINT:Y_SCREEN from the session's up axis";
  // The stand-in's stride starts and key-frames, exactly; foot strikes detected from the markers.
  std::vector<acquisition::RecordingEvent> online, strikes;
  for (const auto& e : back.events) (e.label == "Foot Strike" ? strikes : online).push_back(e);
  ASSERT_EQ(expected_.size(), 7u);  // the file's 4 right strikes (stride starts) and 3 left (key-frames)
  ASSERT_EQ(online.size(), expected_.size()) << log;
  for (std::size_t i = 0; i < expected_.size(); ++i) {
    EXPECT_EQ(online[i].label, expected_[i].label);
    EXPECT_EQ(online[i].context, expected_[i].context);
    EXPECT_NEAR(online[i].time_s, expected_[i].time_s, 2e-6) << i;  // float seconds
  }
  // Each detected strike lies near a strike the lab annotated on that foot (the file's own events,
  // which the detector does not read), and most annotated strikes inside the frames are found.
  const double start = original_->timeOfRow(0), end = original_->timeOfRow(original_->frameCount() - 1);
  std::size_t annotated = 0, found = 0;
  for (const auto& a : original_->events) {
    if (a.label != "Foot Strike" || a.time_s < start || a.time_s > end) continue;
    ++annotated;
    for (const auto& d : strikes)
      if (d.context == a.context && std::abs(d.time_s - (a.time_s - start)) < 0.05) {
        ++found;
        break;
      }
  }
  for (const auto& d : strikes) {
    double best = 1e9;
    for (const auto& a : original_->events)
      if (a.label == "Foot Strike" && a.context == d.context) best = std::min(best, std::abs(d.time_s - (a.time_s - start)));
    EXPECT_LT(best, 0.05) << d.context << " strike at " << d.time_s;
  }
  EXPECT_EQ(annotated, 7u);
  EXPECT_GE(found, 5u);
}

TEST_F(Export, C3dStructureCheckedByAnIndependentReader) {
  const std::string out = dir_->file("pig2.c3d");
  ASSERT_EQ(testing::runAspace({"export", file_, "--c3d", out, "--session", "pig"}, dir_->file("exp2.log")), 0);
  const std::string cmd = "/usr/bin/python3 " + std::string(ASPACE_SOURCE_DIR) + "/tests/replay/check_c3d.py " + out + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  ASSERT_EQ(::pclose(pipe), 0) << text;
  const auto j = nlohmann::json::parse(text);
  SessionFile f(file_);
  const auto frames = recordedFrames(f);
  EXPECT_EQ(j["processor"], 84);
  EXPECT_EQ(j["points"], original_->markers.markerCount());
  EXPECT_EQ(j["first_frame"], 1);
  EXPECT_EQ(j["last_frame"], 95);
  EXPECT_EQ(j["rate"], 30.0);
  EXPECT_FLOAT_EQ(j["scale"].get<float>(), -0.001f);
  EXPECT_EQ(j["units"], nlohmann::json::array({"m"}));
  EXPECT_EQ(j["groups"], nlohmann::json::array({"ANALOG", "EVENT", "EVENT_CONTEXT", "MANUFACTURER", "POINT", "SUBJECTS", "TRIAL"}));
  EXPECT_EQ(j["labels"].get<std::vector<std::string>>(), original_->markers.labels);
  EXPECT_EQ(j["descriptions"].size(), original_->markers.labels.size());
  EXPECT_EQ(j["analog"], 0);
  EXPECT_EQ(j["analog_per_frame"], 0);
  EXPECT_EQ(j["analog_rate"], 0.0);
  EXPECT_EQ(j["screen"], nlohmann::json::array({"+X", "+Z"}));
  // The same events the project's reader sees, in the same order.
  const auto back = acquisition::C3dReader::read(out);
  ASSERT_EQ(j["events"].size(), back.events.size());
  ASSERT_GT(back.events.size(), expected_.size());
  for (std::size_t i = 0; i < back.events.size(); ++i) {
    EXPECT_EQ(j["events"][i]["label"], back.events[i].label);
    EXPECT_EQ(j["events"][i]["context"], back.events[i].context);
    EXPECT_EQ(j["events"][i]["description"], back.events[i].description);
    EXPECT_NEAR(j["events"][i]["time_s"].get<double>(), back.events[i].time_s, 1e-9);
  }
  for (int m = 0; m < original_->markers.markerCount(); ++m) {
    const auto& s = j["frame0"][m];
    if (frames[0].missing(m)) {
      EXPECT_EQ(s[3].get<double>(), -1.0) << m;
    } else {
      EXPECT_EQ(s[0].get<float>(), frames[0].xyz(3 * m)) << m;
      EXPECT_EQ(s[2].get<float>(), frames[0].xyz(3 * m + 2)) << m;
      EXPECT_GE(s[3].get<double>(), 0.0) << m;
    }
  }
}

// py-c3d (third_party/pyc3d), a reader the project did not write, opens the export and reads the
// recorded frames bit for bit, the markers' labels, the up axis and every event.
TEST_F(Export, PyC3dReadsTheExportAsRecorded) {
  const std::string out = dir_->file("pig3.c3d");
  ASSERT_EQ(testing::runAspace({"export", file_, "--c3d", out, "--session", "pig"}, dir_->file("exp3.log")), 0);
  const auto read = aspace::test::readWithPyC3d(out);
  ASSERT_TRUE(read.ok) << read.error;
  auto j = read.file();
  EXPECT_EQ(aspace::test::unexpectedWarnings(j), std::vector<std::string>{});
  SessionFile f(file_);
  const auto frames = recordedFrames(f);
  const int markers = original_->markers.markerCount();
  ASSERT_EQ(j["frames"], frames.size());
  EXPECT_EQ(j["points"], markers);
  EXPECT_EQ(j["first_frame"], 1);
  EXPECT_EQ(j["rate"], 30.0);
  EXPECT_EQ(j["labels"].get<std::vector<std::string>>(), original_->markers.labels);
  EXPECT_EQ(j["screen"], nlohmann::json::array({"+X", "+Z"}));
  ASSERT_EQ(j["xyz"].size(), frames.size() * markers * 3);
  for (std::size_t k = 0; k < frames.size(); ++k)
    for (int m = 0; m < markers; ++m) {
      const std::size_t i = k * markers + m;
      ASSERT_EQ(j["invalid"][i] == 1, frames[k].missing(m)) << k << " " << m;
      if (frames[k].missing(m)) continue;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(j["xyz"][3 * i + c].get<double>(), frames[k].xyz(3 * m + c)) << k << " " << m;
    }
  const auto back = acquisition::C3dReader::read(out);
  ASSERT_EQ(j["events"].size(), back.events.size());
  for (std::size_t i = 0; i < back.events.size(); ++i) {
    EXPECT_EQ(j["events"][i]["label"], back.events[i].label);
    EXPECT_EQ(j["events"][i]["context"], back.events[i].context);
    EXPECT_EQ(j["events"][i]["description"], back.events[i].description);
    EXPECT_NEAR(j["events"][i]["time_s"].get<double>(), back.events[i].time_s, 1e-6);
  }
  for (const auto& e : expected_) {  // the online stand-in's events, at their times
    bool found = false;
    for (const auto& x : j["events"])
      found = found || (x["label"] == e.label && x["context"] == e.context && std::abs(x["time_s"].get<double>() - e.time_s) < 2e-6);
    EXPECT_TRUE(found) << e.label << " at " << e.time_s;
  }
}

TEST_F(Export, TidyCsvHoldsEveryFrameSampleAndEvent) {
  const std::string out = dir_->file("csv");
  ASSERT_EQ(testing::runAspace({"export", file_, "--csv", out}, dir_->file("csv.log")), 0);
  auto lines = [](const std::string& path) {
    std::vector<std::string> v;
    std::ifstream in(path);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const auto frames = lines(out + "/frames.csv"), events = lines(out + "/events.csv"), phase = lines(out + "/phase.csv");
  const int markers = original_->markers.markerCount();
  ASSERT_EQ(frames.size(), 1u + 95u * markers);
  // The 1.0 columns first, in their order; later columns appended.
  EXPECT_TRUE(frames[0].starts_with("session,epoch,sequence,frame,pass,time_s,receive_s,marker,x,y,z,missing,residual,"))
      << frames[0];
  EXPECT_EQ(phase.size(), 1u);  // no online stage ran: header only
  ASSERT_EQ(events.size(), 1u + 6u);  // 3 strides, 3 key-frames
  EXPECT_TRUE(events[0].starts_with("type,session,sequence,frame,keyframe,stride,time_s"));
  // The first stride: stride 1, ended by the second right foot strike, its time exactly as published.
  const auto first_stride = std::find_if(events.begin(), events.end(), [](const std::string& l) { return l.starts_with("stride,"); });
  ASSERT_NE(first_stride, events.end());
  const std::vector<double> right = rightStrikes(*original_);
  char want[64];
  std::snprintf(want, sizeof want, ",1,%.17g,", right.at(1));  // stride index, time_s
  EXPECT_NE(first_stride->find(want), std::string::npos) << *first_stride << " vs " << want;
  // A sample: frame 0, first valid marker, x formatted with 9 significant digits.
  SessionFile f(file_);
  const auto rec = recordedFrames(f);
  int m = 0;
  while (rec[0].missing(m)) ++m;
  char x[32];
  std::snprintf(x, sizeof x, "%.9g", static_cast<double>(rec[0].xyz(3 * m)));
  const std::string& row = frames[1 + m];
  EXPECT_NE(row.find("," + original_->markers.labels[m] + "," + x + ","), std::string::npos) << row;
}

// Replay with --outputs republishes the recorded events too (epoch replaced, everything else kept).
TEST_F(Export, ReplayWithOutputsRepublishesTheRecordedEvents) {
  const std::string ep = dir_->endpoint("out"), again = dir_->file("again.asr");
  Child recorder({"record", "--from", ep, "--out", again, "--flush-interval", "0.2", "--quiet"}, dir_->file("again.log"));
  testing::waitForFile(again, 32);
  ASSERT_EQ(testing::runAspace({"replay", file_, "--publish", ep, "--max", "--outputs", "--wait-subscriber", "10"},
                               dir_->file("again_p.log")), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  recorder.signal(SIGINT);
  ASSERT_EQ(recorder.wait(10), 0);
  auto eventsOf = [](const std::string& path) {
    std::vector<proto::PhaseEvent> out;
    SessionFile f(path);
    stream::WireCodec codec;
    stream::Envelope env;
    f.forEach([&](const RecordView& r) {
      std::string_view topic, payload;
      if (SessionFile::splitMessage(r.body, topic, payload) && codec.decode(topic, payload, env) == stream::DecodeStatus::Ok)
        if (auto* e = std::get_if<proto::PhaseEvent>(&env.message)) out.push_back(*e);
      return true;
    });
    return out;
  };
  const auto before = eventsOf(file_), after = eventsOf(again);
  ASSERT_EQ(before.size(), 6u);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    proto::PhaseEvent a = before[i], b = after[i];
    EXPECT_NE(a.epoch(), b.epoch());
    a.clear_epoch();
    b.clear_epoch();
    EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString()) << i;
  }
  SessionFile f(again);
  EXPECT_EQ(f.statistics().sessions().at("pig").frames, 95u);
  EXPECT_EQ(f.statistics().sessions().at("pig").stride_events, 3u);
  EXPECT_EQ(f.statistics().sessions().at("pig").keyframe_events, 3u);
}

// Seek to a stride: the replay starts at the first frame at or after the recorded foot strike.
TEST_F(Export, ReplaySeeksToTheRecordedStartOfAStride) {
  const std::string ep = dir_->endpoint("stride"), again = dir_->file("stride.asr");
  Child recorder({"record", "--from", ep, "--out", again, "--flush-interval", "0.2", "--quiet"}, dir_->file("stride.log"));
  testing::waitForFile(again, 32);
  ASSERT_EQ(testing::runAspace({"replay", file_, "--publish", ep, "--max", "--start-stride", "2", "--wait-subscriber", "10"},
                               dir_->file("stride_p.log")), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  recorder.signal(SIGINT);
  ASSERT_EQ(recorder.wait(10), 0);
  SessionFile f(again);
  const auto frames = recordedFrames(f);
  ASSERT_FALSE(frames.empty());
  const std::vector<double> strikes = rightStrikes(*original_);  // stride i starts at strike i-1
  const double start = original_->timeOfRow(0);
  const auto first = static_cast<std::uint32_t>(std::ceil((strikes[1] - start) * 30.0 - 1e-9));
  EXPECT_EQ(frames.front().frame(), first);
  EXPECT_GE(frames.front().time_s(), strikes[1]);
  EXPECT_EQ(frames.size(), 95u - first);
}

TEST_F(Export, ErrorsNameTheFileAndTheProblem) {
  std::string log;
  EXPECT_EQ(testing::runAspace({"export", file_, "--c3d", dir_->file("x.c3d"), "--session", "nope"}, dir_->file("e.log"), &log), 1);
  EXPECT_NE(log.find(file_ + ": no frames of session 'nope' recorded"), std::string::npos) << log;
  EXPECT_EQ(testing::runAspace({"export", file_, "--model", dir_->file("m.bin")}, dir_->file("e2.log"), &log), 1);
  EXPECT_NE(log.find("no model embedded"), std::string::npos) << log;
}

TEST_F(Export, EveryRegisteredExporterIsAnOptionAndWritesItsOutput) {
  // The command offers exactly the registry's exporters; each writes what it says it writes.
  std::vector<std::string> names;
  for (const Exporter* e : ExporterRegistry::all()) names.emplace_back(e->name());
  EXPECT_EQ(names, (std::vector<std::string>{"c3d", "csv", "mcap", "trc", "mot", "model"}));
  EXPECT_EQ(ExporterRegistry::find("c3d"), ExporterRegistry::all()[0]);
  EXPECT_EQ(ExporterRegistry::find("mp4"), nullptr);
  std::string help;
  ASSERT_EQ(testing::runAspace({"export", "--help"}, dir_->file("help.log"), &help), 0);
  for (const auto& n : names) EXPECT_NE(help.find("--" + n), std::string::npos) << n << "\n" << help;
  std::string log;
  EXPECT_NE(testing::runAspace({"export", file_}, dir_->file("none.log"), &log), 0);
  EXPECT_NE(log.find("give at least one of --c3d, --csv, --mcap, --trc, --mot, --model"), std::string::npos) << log;
  // Two formats in one call, one summary line each, in registry order.
  const std::string c3d = dir_->file("both.c3d"), csv = dir_->file("both_csv");
  ASSERT_EQ(testing::runAspace({"export", file_, "--csv", csv, "--c3d", c3d}, dir_->file("both.log"), &log), 0) << log;
  EXPECT_LT(log.find("export: pig pass 0 -> " + c3d), log.find("export: " + csv + "/{frames,phase,events}.csv")) << log;
  EXPECT_GT(std::filesystem::file_size(c3d), 512u);
  EXPECT_TRUE(std::filesystem::exists(csv + "/events.csv"));
}


// The online stage's foot events go into the C3D at their own times, as "Foot Strike" / "Foot Off"
// with their foot, and stand in place of the marker-detected strikes. A session file scripted with
// the PiG file's own frames (100 Hz, unresampled) and a FootEvent at each of its annotated foot
// strikes and foot offs, sent as wire 1.3 does (frame_sequence set) and, in a second session, as a
// 1.2 stage did (no frame_sequence: matched by frame number; trusting the absent field as 0 would
// put every event on frame 0, outside the match, and lose it).
TEST(ExportFootEvents, TheStagesFootEventsAreTheC3dsAtTheirTimesFromWire12And13) {
  ScratchDir dir("export_feet");
  const auto original = acquisition::C3dReader::read(dataFile(kPig));
  const double rate = original.rate(), start = original.timeOfRow(0);
  const int rows = original.frameCount(), markers = original.markers.markerCount();
  const double end = original.timeOfRow(rows - 1);
  const std::string file = dir.file("feet.asr");
  std::vector<acquisition::RecordingEvent> expected;
  {
    testing::ScriptedSession s(file);
    for (const std::string session : {"wire13", "wire12"}) {
      proto::SessionInfo info;
      info.set_session(session);
      info.set_epoch(5);
      info.set_rate_hz(rate);
      info.set_up_axis("z");
      for (const auto& l : original.markers.labels) info.add_labels(l);
      s.add(info, "session/" + session);
      for (int k = 0; k < rows; ++k) {
        proto::MarkerFrame f;
        f.set_session(session);
        f.set_epoch(5);
        f.set_sequence(static_cast<std::uint64_t>(k));
        f.set_frame(static_cast<std::uint32_t>(k));
        f.set_time_s(original.timeOfRow(k));
        for (int m = 0; m < markers; ++m) {
          const bool missing = original.markers.isMissing(k, m);
          for (int c = 0; c < 3; ++c)
            f.add_xyz(missing ? NAN : static_cast<float>(original.markers.positions(k, 3 * m + c)));
          f.add_missing(missing);
          f.add_residual(missing ? -1.0f : 0.0f);
        }
        s.add(f, "frames/" + session);
      }
    }
    std::uint64_t sequence = 0;
    for (const auto& e : original.events) {
      if ((e.label != "Foot Strike" && e.label != "Foot Off") || (e.context != "Left" && e.context != "Right")) continue;
      if (e.time_s < start || e.time_s > end) continue;
      const auto frame = static_cast<std::uint32_t>(std::ceil((e.time_s - start) * rate - 1e-9));
      for (const std::string session : {"wire13", "wire12"}) {
        proto::PhaseEvent pe;
        pe.set_session(session);
        pe.set_epoch(9);
        pe.set_sequence(sequence++);
        pe.set_frame(frame);
        pe.set_time_s(e.time_s);
        if (session == "wire13") pe.set_frame_sequence(frame);  // capture numbers one pass's frames from 0
        pe.mutable_foot()->set_foot(e.context == "Left" ? proto::FOOT_LEFT : proto::FOOT_RIGHT);
        pe.mutable_foot()->set_kind(e.label == "Foot Off" ? proto::FOOT_OFF : proto::FOOT_STRIKE);
        pe.mutable_foot()->set_time_s(e.time_s);
        s.add(pe, "events/" + session, session == "wire13" ? stream::WireCodec::kMinor : 2u);
      }
      expected.push_back({e.label, e.context, e.time_s - start, "", ""});
    }
    s.close();
  }
  std::stable_sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  ASSERT_GE(expected.size(), 10u) << "the file annotates 7 foot strikes and its foot offs";
  for (const std::string session : {"wire13", "wire12"}) {
    SCOPED_TRACE(session);
    const std::string out = dir.file(session + ".c3d");
    std::string log;
    ASSERT_EQ(testing::runAspace({"export", file, "--c3d", out, "--session", session}, dir.file(session + ".log"), &log), 0)
        << log;
    EXPECT_NE(log.find(std::to_string(expected.size()) + " foot strikes and foot offs of the online stage"),
              std::string::npos)
        << log;
    const auto back = acquisition::C3dReader::read(out);
    EXPECT_EQ(back.frameCount(), rows);
    ASSERT_EQ(back.events.size(), expected.size()) << log;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(back.events[i].label, expected[i].label) << i;
      EXPECT_EQ(back.events[i].context, expected[i].context) << i;
      EXPECT_NEAR(back.events[i].time_s, expected[i].time_s, 2e-6) << i;  // float seconds
      EXPECT_NE(back.events[i].description.find("as the online stage detected it"), std::string::npos) << i;
    }
  }
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
