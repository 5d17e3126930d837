// Every export of a real looping session (real `aspace capture --loop` -> real `aspace online` ->
// `aspace record`, subject 35 tracked with a model of subject 07) read back: C3D per loop pass
// (the project's reader, py-c3d and the struct check: samples, numbered key-frames, stride
// starts, no duplicates, nothing outside the frames), the wire's strides (none of zero duration,
// the first after each loop restart flagged), TRC and MOT, MCAP (the project's reader, then
// @mcap/core and protobufjs from npm, then `aspace replay` of the MCAP file), and CSV row counts.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <iostream>
#include <set>

#include "ReplayTestSupport.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/acquisition/TrcWriter.h"
#include "aspace/replay/McapReader.h"
#include "aspace/replay/McapSession.h"
#include "aspace/replay/RecordedSession.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/stream/WireCodec.h"
#include "common/NodePackages.h"
#include "common/PyC3d.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::Child;
using testing::ScratchDir;
using testing::dataFile;
using json = nlohmann::json;

bool waitForText(Child& c, const std::string& text, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (c.output().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string run(const std::string& cmd, int* status) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string text;
  if (!pipe) return text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  *status = ::pclose(pipe);
  return text;
}

struct Message {
  std::string topic, payload;
  std::int64_t receive_ns = 0;
};
std::vector<Message> messagesOf(const SessionFile& f) {
  std::vector<Message> out;
  f.forEach([&](const RecordView& r) {
    std::string_view topic, payload;
    if (r.type == RecordType::Message && SessionFile::splitMessage(r.body, topic, payload))
      out.push_back({std::string(topic), std::string(payload), r.receive_ns});
    return true;
  });
  return out;
}

class LiveExport : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string cmu = dataFile("amc/cmu/");
    model_ = dir_.file("m07.aspace");
    std::vector<std::string> train = {"evaluate", cmu + "35_01.amc", "--json", "--save-model", model_, "--train"};
    for (int i = 1; i <= 6; ++i) train.push_back(cmu + "07_0" + std::to_string(i) + ".amc");
    std::string log;
    ASSERT_EQ(testing::runAspace(train, dir_.file("train.log"), &log, 120), 0) << log;
    const std::string cap = dir_.endpoint("cap"), onl = dir_.endpoint("onl");
    file_ = dir_.file("live.asr");
    Child recorder({"record", "--from", cap, onl, "--out", file_, "--model", model_, "--flush-interval", "0.2", "--quiet"},
                   dir_.file("rec.log"));
    Child online({"online", "--model", model_, "--frames", cap, "--frames-state", "-", "--publish", onl, "--state", "-"},
                 dir_.file("onl.log"));
    ASSERT_TRUE(waitForText(online, "publishing on", 20)) << online.output();
    testing::waitForFile(file_, 32);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Child capture({"capture", cmu + "35_01.amc", "--session", "s35", "--publish", cap, "--no-state", "--loop", "--speed",
                   "4", "--info-interval", "0.2", "--quiet"},
                  dir_.file("cap.log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(3500));
    capture.signal(SIGINT);
    ASSERT_EQ(capture.wait(10), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));  // the online stage's last outputs
    recorder.signal(SIGINT);
    ASSERT_EQ(recorder.wait(10), 0);
    online.signal(SIGINT);
    ASSERT_EQ(online.wait(10), 0);
  }
  ScratchDir dir_{"live_export"};
  std::string model_, file_;
};

TEST_F(LiveExport, EveryFormatReadsBackAndStridesAreMeasuredOncePerPass) {
  SessionFile file(file_);
  const RecordedSession s(file, "s35");
  ASSERT_GE(s.passes().size(), 3u) << "the recording must span loop restarts";
  std::size_t strides = 0;
  // The wire: every stride measured (duration > 0); the first after each (re)acquisition, which
  // every loop restart forces, flagged, and no other.
  std::set<std::uint32_t> passes_with_strides;
  bool expect_first = true;
  std::uint32_t pass_seen = 0;
  for (const auto& e : s.events()) {
    ASSERT_NE(e.frame, RecordedSession::npos) << "a 1.3 event names the frame it was detected on";
    EXPECT_EQ(e.message.pass(), s.frames()[e.frame].message.pass());
    if (e.message.pass() != pass_seen) expect_first = true;  // the tracker starts again at the seam
    pass_seen = e.message.pass();
    if (e.message.has_tracking() && e.message.tracking().to() == proto::TRACKING_LOCKED) expect_first = true;
    if (!e.message.has_stride()) continue;
    const auto& k = e.message.stride();
    ++strides;
    passes_with_strides.insert(e.message.pass());
    EXPECT_GT(k.duration_s(), 0.2) << "stride " << k.stride();
    EXPECT_NEAR(k.cadence_steps_per_min(), 120.0 / k.duration_s(), 1e-9);
    EXPECT_NEAR(k.start_time_s(), e.message.time_s() - k.duration_s(), 1e-9);
    EXPECT_EQ(k.first_after_acquisition(), expect_first) << "pass " << e.message.pass() << " stride " << k.stride();
    expect_first = false;
  }
  EXPECT_GE(strides, 4u);
  EXPECT_GE(passes_with_strides.size(), 2u);

  const std::string c3d = dir_.file("s.c3d"), trc = dir_.file("s.trc"), mot = dir_.file("s.mot"), mcap = dir_.file("s.mcap"),
                    csv = dir_.file("csv");
  std::string log;
  ASSERT_EQ(testing::runAspace({"export", file_, "--c3d", c3d, "--trc", trc, "--mot", mot, "--mcap", mcap, "--csv", csv},
                               dir_.file("export.log"), &log),
            0)
      << log;

  // C3D and TRC, one file per pass.
  const double rate = s.rate();
  std::size_t keyframes = 0, stride_starts = 0, foot_strikes = 0, foot_offs = 0;
  std::vector<std::string> c3d_files;  // every pass through py-c3d in one process
  for (const auto& pass : s.passes()) c3d_files.push_back(dir_.file("s-pass" + std::to_string(pass.pass) + ".c3d"));
  const auto py_read = aspace::test::readWithPyC3d(c3d_files);
  ASSERT_TRUE(py_read.ok) << py_read.error;
  for (std::size_t pass_index = 0; pass_index < s.passes().size(); ++pass_index) {
    const auto& pass = s.passes()[pass_index];
    SCOPED_TRACE("pass " + std::to_string(pass.pass));
    const std::string suffix = "-pass" + std::to_string(pass.pass);
    const auto back = acquisition::C3dReader::read(dir_.file("s" + suffix + ".c3d"));
    EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
    const std::size_t rows = s.rowCount(pass, 1 << 20);
    ASSERT_EQ(static_cast<std::size_t>(back.frameCount()), rows);
    EXPECT_EQ(back.first_frame, static_cast<int>(s.frames()[pass.first].message.frame()) + 1);
    EXPECT_EQ(back.markers.labels.size(), static_cast<std::size_t>(s.info().labels_size()));
    for (std::size_t i = pass.first; i <= pass.last; ++i) {
      const auto& f = s.frames()[i].message;
      const int row = static_cast<int>(f.sequence() - s.frames()[pass.first].message.sequence());
      for (int m = 0; m < f.missing_size(); ++m) {
        ASSERT_EQ(back.markers.isMissing(row, m), f.missing(m));
        if (!f.missing(m))
          for (int c = 0; c < 3; ++c) ASSERT_EQ(back.markers.positions(row, 3 * m + c), static_cast<double>(f.xyz(3 * m + c)));
      }
    }
    const double first = back.timeOfRow(0), last = back.timeOfRow(back.frameCount() - 1);
    std::set<std::tuple<std::string, std::string, long>> seen;
    for (const auto& e : back.events) {
      EXPECT_GE(e.time_s, first - 1e-6) << e.label;
      EXPECT_LE(e.time_s, last + 1e-6) << e.label;
      EXPECT_TRUE(seen.insert({e.label, e.context, std::lround(e.time_s * 1000)}).second) << "duplicate " << e.label << " at " << e.time_s;
      if (e.label.rfind("Keyframe ", 0) == 0) {
        ++keyframes;
        const int n = std::stoi(e.label.substr(9));
        EXPECT_GE(n, 1);
        EXPECT_LE(n, 6);
        EXPECT_EQ(e.context, "General");
      } else if (e.label == "Stride Start") {
        ++stride_starts;
      } else {
        // The online stage's own foot events (wire 1.1), both feet.
        EXPECT_TRUE(e.label == "Foot Strike" || e.label == "Foot Off") << e.label;
        EXPECT_TRUE(e.context == "Left" || e.context == "Right") << e.context;
        ++(e.label == "Foot Off" ? foot_offs : foot_strikes);
        EXPECT_NE(e.description.find("online stage"), std::string::npos) << "from the wire, not the markers: " << e.description;
      }
    }
    int status = 0;
    const std::string check = run("/usr/bin/python3 " + std::string(ASPACE_SOURCE_DIR) + "/tests/replay/check_c3d.py " +
                                      dir_.file("s" + suffix + ".c3d"),
                                  &status);
    EXPECT_EQ(status, 0) << check;
    // py-c3d, a reader the project did not write: the same frames, samples and events.
    auto py = py_read.files[pass_index];
    EXPECT_EQ(aspace::test::unexpectedWarnings(py), std::vector<std::string>{});
    EXPECT_EQ(py["frames"], back.frameCount());
    EXPECT_EQ(py["first_frame"], back.first_frame);
    EXPECT_EQ(py["labels"].get<std::vector<std::string>>(), back.markers.labels);
    ASSERT_EQ(py["xyz"].size(), static_cast<std::size_t>(back.frameCount() * back.markers.markerCount() * 3));
    for (int f = 0; f < back.frameCount(); ++f)
      for (int m = 0; m < back.markers.markerCount(); ++m) {
        const std::size_t k = static_cast<std::size_t>(f * back.markers.markerCount() + m);
        ASSERT_EQ(py["invalid"][k] == 1, back.markers.isMissing(f, m));
        if (back.markers.isMissing(f, m)) continue;
        for (int c = 0; c < 3; ++c) ASSERT_EQ(py["xyz"][3 * k + c].get<double>(), back.markers.positions(f, 3 * m + c));
      }
    ASSERT_EQ(py["events"].size(), back.events.size());
    for (std::size_t i = 0; i < back.events.size(); ++i) {
      EXPECT_EQ(py["events"][i]["label"], back.events[i].label);
      EXPECT_EQ(py["events"][i]["context"], back.events[i].context);
      EXPECT_NEAR(py["events"][i]["time_s"].get<double>(), back.events[i].time_s, 1e-6);
    }
    // TRC: the same samples, turned to Y up.
    const auto t = acquisition::TrcReader::read(dir_.file("s" + suffix + ".trc"));
    ASSERT_EQ(t.frameCount(), back.frameCount());
    const auto turn = acquisition::TrcWriter::toYUp(back.declared_up_axis);
    for (int f = 0; f < back.frameCount(); ++f)
      for (int m = 0; m < back.markers.markerCount(); ++m) {
        ASSERT_EQ(t.markers.isMissing(f, m), back.markers.isMissing(f, m));
        if (!back.markers.isMissing(f, m))
          for (int a = 0; a < 3; ++a)
            ASSERT_EQ(static_cast<float>(t.markers.positions(f, 3 * m + a)),
                      static_cast<float>(turn.sign[a] * back.markers.positions(f, 3 * m + turn.index[a])));
      }
    EXPECT_NEAR(t.timeOfRow(0), back.timeOfRow(0), 1e-9);
    // MOT: a header OpenSim reads, one row per phase state of the pass, exact values.
    std::ifstream in(dir_.file("s" + suffix + ".mot"));
    std::string line;
    std::map<std::string, std::string> header;
    while (std::getline(in, line) && line != "endheader")
      if (const auto eq = line.find('='); eq != std::string::npos) header[line.substr(0, eq)] = line.substr(eq + 1);
    std::vector<std::vector<std::string>> table;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, '\t');) cells.push_back(c);
      table.push_back(cells);
    }
    ASSERT_FALSE(table.empty());
    EXPECT_EQ(header["version"], "1");
    EXPECT_EQ(header["inDegrees"], "no");
    EXPECT_EQ(std::stoul(header["nRows"]), table.size() - 1);
    EXPECT_EQ(std::stoul(header["nColumns"]), table[0].size());
    EXPECT_EQ(table[0][0], "time");
    for (const auto& row : table) ASSERT_EQ(row.size(), table[0].size());
    std::vector<const RecordedSession::Phase*> phases;
    for (const auto& p : s.phases())
      if (p.frame != RecordedSession::npos && p.frame >= pass.first && p.frame <= pass.last) phases.push_back(&p);
    ASSERT_EQ(phases.size(), table.size() - 1);
    for (std::size_t r = 0; r < phases.size(); ++r) {
      EXPECT_EQ(std::stod(table[r + 1][1]), phases[r]->message.phase());
      EXPECT_NEAR(std::stod(table[r + 1][0]), phases[r]->message.frame() / rate, 1e-9);
    }
  }
  EXPECT_GE(keyframes, 10u);
  EXPECT_GE(foot_strikes, 4u);
  EXPECT_GE(foot_offs, 4u);
  EXPECT_GE(stride_starts, strides);

  // MCAP, by the project's reader: every recorded message, same topic, payload and receive time.
  const auto original = messagesOf(file);
  {
    McapReader reader(mcap);
    EXPECT_EQ(reader.messages().size(), original.size());
    EXPECT_GE(reader.chunks(), 1u);
    ASSERT_EQ(reader.attachments().size(), 1u);
    EXPECT_EQ(std::string(reader.attachments()[0].data), testing::readBytes(model_));
    const auto back = McapSession::open(mcap);
    const auto again = messagesOf(*back);
    ASSERT_EQ(again.size(), original.size());
    for (std::size_t i = 0; i < original.size(); ++i) {
      ASSERT_EQ(again[i].topic, original[i].topic) << i;
      ASSERT_EQ(again[i].payload, original[i].payload) << i;
      ASSERT_EQ(again[i].receive_ns, original[i].receive_ns) << i;
    }
    EXPECT_EQ(back->attachment(SessionFormat::kAttachmentModel), testing::readBytes(model_));
  }
  // MCAP, by @mcap/core and protobufjs: counts per channel and every message decoded.
  if (!aspace::test::haveNode()) {
    if (aspace::test::underCi()) ADD_FAILURE() << "node and npm are needed under CI=true (scripts/install-deps installs them)";
    else std::cerr << "[ SKIPPED  ] the @mcap/core check: node and npm are not installed (scripts/install-deps installs them)\n";
  } else {
    std::string why;
    const std::string modules = aspace::test::nodeModules("tests/js", &why);
    ASSERT_FALSE(modules.empty()) << why;
    int status = 0;
    const std::string out =
        run("NODE_PATH='" + modules + "' node " + std::string(ASPACE_SOURCE_DIR) + "/tests/js/check_mcap.js " + mcap, &status);
    ASSERT_EQ(status, 0) << out;
    const json j = json::parse(out);
    std::map<std::string, std::size_t> per_topic;
    for (const auto& m : original) ++per_topic[m.topic];
    ASSERT_EQ(j["channels"].size(), per_topic.size()) << out;
    for (const auto& [topic, n] : per_topic) {
      const json& c = j["channels"][topic];
      EXPECT_EQ(c["count"], n) << topic;
      EXPECT_EQ(c["stream"], n) << topic;
      EXPECT_EQ(c["decoded"], n) << topic;
      EXPECT_EQ(c["encoding"], "protobuf");
      EXPECT_EQ(c["metadata"]["session"], "s35");
      EXPECT_LE(std::stoull(c["first_publish_time"].get<std::string>()), std::stoull(c["first_log_time"].get<std::string>()));
    }
    EXPECT_EQ(j["channels"]["frames/s35"]["schema"], "aspace.proto.MarkerFrame");
    EXPECT_EQ(j["channels"]["events/s35"]["schema"], "aspace.proto.PhaseEvent");
    EXPECT_EQ(j["channels"]["phase/s35"]["first"]["status"].get<std::string>().rfind("TRACKING_", 0), 0u);
    EXPECT_EQ(j["messages"], original.size());
    EXPECT_EQ(j["statistics"]["messages"], std::to_string(original.size()));
    EXPECT_EQ(j["attachments"][0]["media_type"], "application/vnd.aspace.model+protobuf");
    // Log times on the wall clock: within a day of the recording's creation.
    const double created_s = file.createdUnixNs() * 1e-9;
    EXPECT_NEAR(std::stoull(j["channels"]["frames/s35"]["first_log_time"].get<std::string>()) * 1e-9, created_s, 86400);
  }
  // MCAP replayed by `aspace replay`: the same frames again.
  {
    const std::string ep = dir_.endpoint("rep"), again = dir_.file("again.asr");
    Child recorder({"record", "--from", ep, "--out", again, "--flush-interval", "0.2", "--quiet"}, dir_.file("again.log"));
    testing::waitForFile(again, 32);
    ASSERT_EQ(testing::runAspace({"replay", mcap, "--publish", ep, "--max", "--wait-subscriber", "10"}, dir_.file("rep.log"), &log), 0)
        << log;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    recorder.signal(SIGINT);
    ASSERT_EQ(recorder.wait(10), 0);
    SessionFile replayed(again);
    EXPECT_EQ(replayed.statistics().sessions().at("s35").frames, file.statistics().sessions().at("s35").frames);
  }
  // CSV: a row per marker per frame, per phase state, per event.
  auto rows = [](const std::string& path) {
    int status = 0;
    const std::string out = run("/usr/bin/python3 -c \"import csv,sys; r=list(csv.reader(open(sys.argv[1], newline=''))); "
                                "print(len(r)-1, sum(len(x)!=len(r[0]) for x in r))\" " + path, &status);
    return out;
  };
  const auto& counts = file.statistics().sessions().at("s35");
  EXPECT_EQ(rows(csv + "/frames.csv"), std::to_string(counts.frames * counts.markers) + " 0\n");
  EXPECT_EQ(rows(csv + "/phase.csv"), std::to_string(counts.phase_states) + " 0\n");
  EXPECT_EQ(rows(csv + "/events.csv"), std::to_string(counts.events) + " 0\n");
  // The stage's foot events as CSV rows of type "foot" with their foot and kind.
  std::size_t wire_feet = 0, csv_feet = 0;
  for (const auto& e : s.events()) wire_feet += e.message.has_foot() ? 1 : 0;
  std::ifstream events_csv(csv + "/events.csv");
  for (std::string line; std::getline(events_csv, line);)
    if (line.starts_with("foot,")) {
      ++csv_feet;
      EXPECT_TRUE(line.find(",left strike,") != std::string::npos || line.find(",right strike,") != std::string::npos ||
                  line.find(",left off,") != std::string::npos || line.find(",right off,") != std::string::npos)
          << line;
    }
  EXPECT_GT(wire_feet, 0u);
  EXPECT_EQ(csv_feet, wire_feet);
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
