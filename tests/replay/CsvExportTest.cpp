// CSV export against hostile content: labels, limb names and reasons with commas, quotes, line
// breaks and non-ASCII text. Python's csv module (an independent RFC 4180 reader) must find every
// row as long as its header, and the values must come back exactly; frames recorded before the
// session's first SessionInfo carry its labels; wire 1.0 outputs get their pass and frame sequence
// from the frames and phase states around them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "ReplayTestSupport.h"
#include "ScriptedSession.h"
#include "aspace/replay/CsvTable.h"
#include "aspace/replay/SessionExporter.h"
#include "aspace/replay/SessionWriter.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::ScratchDir;

const std::vector<std::string> kHostile{"LASI", "a,b", "say \"hi\"", "line\nbreak", "ünï,cødé\r\n\"", ""};

using Session = testing::ScriptedSession;

proto::MarkerFrame frame(std::uint64_t sequence, std::uint32_t pass, int markers) {
  proto::MarkerFrame f;
  f.set_session("s");
  f.set_epoch(7);
  f.set_sequence(sequence);
  f.set_frame(static_cast<std::uint32_t>(sequence % 5));
  f.set_pass(pass);
  f.set_time_s(0.1 * (sequence % 5));
  for (int k = 0; k < markers; ++k) {
    const bool missing = (sequence + k) % 4 == 0;
    for (int c = 0; c < 3; ++c) f.add_xyz(missing ? NAN : 0.1f * k + 0.01f * c + 1e-7f * sequence);
    f.add_missing(missing);
    f.add_residual(missing ? -1.0f : 0.0005f);
  }
  return f;
}

/// Rows of an RFC 4180 file, parsed here (quoted fields, doubled quotes, line breaks inside quotes).
std::vector<std::vector<std::string>> parseCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(field), field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field), field.clear();
      rows.emplace_back();
    } else {
      field += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

TEST(CsvExport, HostileLabelsNeverChangeARowsFieldCount) {
  ScratchDir dir("csv");
  const std::string file = dir.file("hostile.asr");
  const int markers = static_cast<int>(kHostile.size());
  {
    Session s(file);
    s.add(frame(0, 0, markers), "frames/s");  // before the first SessionInfo
    s.add(frame(1, 0, markers), "frames/s");
    proto::SessionInfo info;
    info.set_session("s");
    info.set_epoch(7);
    info.set_rate_hz(10);
    info.set_subject("Ø, \"x\"");
    for (const auto& l : kHostile) info.add_labels(l);
    s.add(info, "session/s");
    for (std::uint64_t q = 2; q < 10; ++q) {
      s.add(frame(q, q >= 5 ? 1 : 0, markers), "frames/s");
      proto::PhaseState p;
      p.set_session("s");
      p.set_sequence(q);
      p.set_epoch(9);
      p.set_frame(static_cast<std::uint32_t>(q % 5));
      p.set_frame_sequence(q);
      p.set_pass(q >= 5 ? 1 : 0);
      p.set_phase(0.1 * q);
      p.set_status(proto::TRACKING_LOCKED);
      for (int k = 0; k < 3; ++k) p.add_aspace(0.5 * k - 1e-9 * q);
      p.mutable_latency()->set_capture_ns(100 + q);
      p.mutable_latency()->set_published_ns(200 + q);
      p.mutable_latency()->set_arrived_ns(q == 3 ? 300 : 0);
      // One from a 1.0 stage and one from a 1.2 stage (LatencyRecord.arrived_ns, but no pass yet,
      // read as 0): neither pass may be trusted.
      if (q == 8) p.clear_pass();
      s.add(p, "phase/s", q == 7 ? 0 : q == 8 ? 2 : stream::WireCodec::kMinor);
    }
    proto::PhaseEvent e;
    e.set_session("s");
    e.set_epoch(9);
    e.set_frame(2);
    e.set_frame_sequence(7);
    e.set_pass(1);
    e.mutable_keyframe()->set_index(0);
    s.add(e, "events/s");
    e.mutable_stride()->set_stride(3);
    e.mutable_stride()->set_duration_s(1.1);
    e.mutable_stride()->set_first_after_acquisition(true);
    s.add(e, "events/s");
    e.mutable_tracking()->set_from(proto::TRACKING_ACQUIRING);
    e.mutable_tracking()->set_to(proto::TRACKING_LOCKED);
    e.mutable_tracking()->set_reason("confident, \"really\"\nsecond line");
    s.add(e, "events/s");
    auto* summary = e.mutable_summary();
    summary->set_stride(3);
    for (const auto& [limb, d] : std::vector<std::pair<std::string, double>>{{"left,arm", 0.25}, {"quote\"d", 0.125}}) {
      auto* l = summary->add_limbs();
      l->set_limb(limb);
      l->set_deviation(d);
    }
    s.add(e, "events/s");
    proto::PhaseEvent old = e;  // a 1.0 event: no frame_sequence or pass on the wire
    old.clear_frame_sequence();
    old.clear_pass();
    old.mutable_keyframe()->set_index(4);
    s.add(old, "events/s", 0);
    s.close();
  }
  SessionFile f(file);
  const std::string out = dir.file("out");
  SessionExporter(f).writeCsv(out, {});

  // 1. An independent RFC 4180 reader: every row as long as its header.
  const std::string cmd = "/usr/bin/python3 -c \"import csv, json, sys\n"
                          "out = {}\n"
                          "for name in ('frames', 'phase', 'events'):\n"
                          "    rows = list(csv.reader(open(sys.argv[1] + '/' + name + '.csv', newline='', encoding='utf-8')))\n"
                          "    out[name] = {'header': len(rows[0]), 'rows': len(rows) - 1,\n"
                          "                 'ragged': sum(1 for r in rows if len(r) != len(rows[0]))}\n"
                          "print(json.dumps(out))\" " + out + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  ASSERT_EQ(::pclose(pipe), 0) << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["frames"]["ragged"], 0) << text;
  EXPECT_EQ(j["phase"]["ragged"], 0) << text;
  EXPECT_EQ(j["events"]["ragged"], 0) << text;
  EXPECT_EQ(j["frames"]["rows"], 10 * markers);
  EXPECT_EQ(j["phase"]["rows"], 8);
  EXPECT_EQ(j["events"]["rows"], 5);

  // 2. The values, exactly.
  const auto frames = parseCsv(out + "/frames.csv");
  const auto& fh = frames[0];
  for (const auto& row : frames) ASSERT_EQ(row.size(), fh.size());
  for (std::size_t r = 1; r < frames.size(); ++r) {
    const std::size_t k = static_cast<std::size_t>(std::stoi(frames[r][column(fh, "marker_index")]));
    EXPECT_EQ(frames[r][column(fh, "marker")], kHostile[k]) << "row " << r << ": labels from the SessionInfo, even before it";
  }
  EXPECT_EQ(frames[1][column(fh, "sequence")], "0");
  char want[40];
  std::snprintf(want, sizeof want, "%.9g", static_cast<double>(frame(2, 0, markers).xyz(3)));
  EXPECT_EQ(frames[2 * markers + 2][column(fh, "x")], want) << "marker 1 of frame 2, float exactly";
  const auto phase = parseCsv(out + "/phase.csv");
  const auto& ph = phase[0];
  std::snprintf(want, sizeof want, "%.17g", 0.5 * 2 - 1e-9 * 2);
  EXPECT_EQ(phase[1][column(ph, "aspace_3")], want) << "double exactly";
  EXPECT_EQ(phase[1][column(ph, "status")], "locked");
  EXPECT_EQ(phase[1][column(ph, "latency_published_ns")], "202");
  EXPECT_EQ(phase[6][column(ph, "schema")], "1.0");
  EXPECT_EQ(phase[6][column(ph, "pass")], "1") << "a 1.0 phase state: its pass from the frame it names";
  EXPECT_EQ(phase[7][column(ph, "schema")], "1.2");
  EXPECT_EQ(phase[7][column(ph, "pass")], "1") << "a 1.2 phase state has no pass: its pass from the frame it names";
  EXPECT_EQ(phase[2][column(ph, "latency_arrived_ns")], "300");
  EXPECT_EQ(phase[1][column(ph, "latency_arrived_ns")], "0");
  const auto events = parseCsv(out + "/events.csv");
  const auto& eh = events[0];
  EXPECT_EQ(events[1][column(eh, "type")], "keyframe");
  EXPECT_EQ(events[1][column(eh, "keyframe")], "0") << "key-frame 0 is a value, not a blank";
  EXPECT_EQ(events[2][column(eh, "first_after_acquisition")], "1");
  EXPECT_EQ(events[3][column(eh, "reason")], "confident, \"really\"\nsecond line");
  EXPECT_EQ(events[3][column(eh, "tracking_to")], "locked");
  EXPECT_EQ(events[4][column(eh, "deviation_left,arm_rad")], "0.25");
  EXPECT_EQ(events[4][column(eh, "deviation_quote\"d_rad")], "0.125");
  EXPECT_EQ(events[5][column(eh, "frame_sequence")], "7") << "a 1.0 event: from the phase state of its frame";
  EXPECT_EQ(events[5][column(eh, "pass")], "1");
}

TEST(CsvExport, ARaggedRowIsRefusedBeforeItIsWritten) {
  ScratchDir dir("csvrow");
  CsvTable t(dir.file("t.csv"), {"a", "b"});
  t.text("x").text("y").endRow();
  t.text("only one");
  EXPECT_THROW(t.endRow(), std::logic_error);
  t.text("1").text("2").endRow();
  t.finish();
  EXPECT_EQ(parseCsv(dir.file("t.csv")), (std::vector<std::vector<std::string>>{{"a", "b"}, {"x", "y"}, {"1", "2"}}));
  EXPECT_EQ(CsvTable::quote("a\"b"), "\"a\"\"b\"");
  EXPECT_EQ(CsvTable::quote("plain"), "plain");
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
