// C3dWriter against the C3D manual's consistency rules, one by one (docs/exports.md lists them),
// read back with the project's own header and parameter decoders, field by field; then the whole
// file through C3dReader (samples, events with descriptions, up axis). The rules are what other
// readers check: py-c3d refuses a file whose word 10 and ANALOG:RATE disagree (it did ours). Each
// file is then opened by py-c3d (third_party/pyc3d), a reader the project did not write, and what it
// reads is compared with the recording field by field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/PyC3d.h"

#include "aspace/acquisition/C3dHeader.h"
#include "aspace/acquisition/C3dParameters.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/C3dWriter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;

namespace {

Recording walk(int frames, int markers, char up, std::vector<RecordingEvent> events) {
  Recording r;
  r.file = "synthetic";
  r.first_frame = 31;
  r.subject = "S01";
  r.declared_up_axis = up;
  r.markers.rate_hz = 30.0;
  for (int m = 0; m < markers; ++m) r.markers.labels.push_back("M" + std::to_string(m));
  r.markers.resize(frames, markers);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m)
      if ((f + m) % 7 != 0)  // some samples missing
        r.markers.setPosition(f, m, Eigen::Vector3d(0.001 * f + m, 0.5 - 0.01 * m, 1.0 + 0.1 * std::sin(0.1 * f)));
  r.events = std::move(events);
  return r;
}

struct Decoded {
  std::vector<std::uint8_t> bytes;
  C3dHeader header;
  C3dParameters params;
  std::vector<std::string> warnings;
  int parameter_blocks = 0;
  int processor = 0;
};

Decoded decode(const Recording& r) {
  Decoded d;
  d.bytes = C3dWriter::encode(r);
  const C3dNumberDecoder decoder(C3dProcessor::intel);
  d.header = C3dHeader::parse(std::span<const std::uint8_t>(d.bytes).first(512), decoder);
  const std::size_t p0 = (d.header.parameter_block - 1) * 512;
  d.parameter_blocks = d.bytes.at(p0 + 2);
  d.processor = d.bytes.at(p0 + 3);
  d.params.parse(std::span<const std::uint8_t>(d.bytes).subspan(p0), d.parameter_blocks * 512u, decoder, r.file, d.warnings);
  return d;
}

double number(const Decoded& d, const char* group, const char* name) {
  const C3dParameter* p = d.params.find(group, name);
  EXPECT_NE(p, nullptr) << group << ":" << name << " missing";
  return p && !p->numbers.empty() ? p->numbers[0] : NAN;
}

std::vector<std::string> strings(const Decoded& d, const char* group, const char* name) {
  EXPECT_NE(d.params.find(group, name), nullptr) << group << ":" << name << " missing";
  return d.params.strings(group, name);
}

/// Every rule the writer promises; `frames`, `points` and the events are the recording's.
void expectConformant(const Recording& r) {
  const Decoded d = decode(r);
  const int points = r.markers.markerCount(), frames = r.frameCount();
  const auto& h = d.header;
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  // 1. Header word 1: parameter section at block 2, key 0x50; the parameter section's own header
  //    has the key, its block count and processor 84 (Intel).
  EXPECT_EQ(h.parameter_block, 2);
  EXPECT_EQ(d.bytes[1], 0x50);
  EXPECT_EQ(d.bytes[512 + 1], 0x50);
  EXPECT_EQ(d.processor, 84);
  // 2. Word 2 = POINT:USED.
  EXPECT_EQ(h.point_count, points);
  EXPECT_EQ(d.params.find("POINT", "USED")->unsignedNumber(0), points);
  // 3. Word 3 (analog samples per frame, all channels) = ANALOG:USED x word 10.
  EXPECT_EQ(h.analog_per_frame, number(d, "ANALOG", "USED") * h.analog_samples_per_frame);
  // 4. ANALOG:RATE = word 10 x POINT:RATE (no analog: both 0).
  EXPECT_EQ(number(d, "ANALOG", "RATE"), h.analog_samples_per_frame * number(d, "POINT", "RATE"));
  EXPECT_EQ(h.analog_samples_per_frame, 0);
  // 5. Words 4-5 hold the first and last frame (last capped at 65535); POINT:FRAMES (LONG_FRAMES
  //    beyond 65535) the count; TRIAL:ACTUAL_START_FIELD / END_FIELD the full numbers.
  EXPECT_EQ(h.first_frame, r.first_frame);
  const long last = r.first_frame + frames - 1;
  EXPECT_EQ(h.last_frame, std::min(last, 65535L));
  if (frames <= 65535) EXPECT_EQ(d.params.find("POINT", "FRAMES")->unsignedNumber(0), frames);
  else EXPECT_EQ(number(d, "POINT", "LONG_FRAMES"), frames);
  const C3dParameter* start = d.params.find("TRIAL", "ACTUAL_START_FIELD");
  const C3dParameter* end = d.params.find("TRIAL", "ACTUAL_END_FIELD");
  ASSERT_TRUE(start && end);
  EXPECT_EQ(start->unsignedNumber(0) + 65536 * start->unsignedNumber(1), r.first_frame);
  EXPECT_EQ(end->unsignedNumber(0) + 65536 * end->unsignedNumber(1), last);
  // 6. Words 7-8 = POINT:SCALE, negative (float storage).
  EXPECT_EQ(h.scale, static_cast<float>(number(d, "POINT", "SCALE")));
  EXPECT_LT(h.scale, 0.0f);
  // 7. Word 9 = POINT:DATA_START, the block right after the parameter section.
  EXPECT_EQ(h.data_start_block, number(d, "POINT", "DATA_START"));
  EXPECT_EQ(h.data_start_block, 2 + d.parameter_blocks);
  // 8. Words 11-12 = POINT:RATE.
  EXPECT_EQ(h.rate_hz, static_cast<float>(number(d, "POINT", "RATE")));
  // 9. One label and one description per point (255 per parameter: LABELS, LABELS2, ...).
  auto all = [&](const char* base) {
    std::vector<std::string> out;
    for (int k = 1;; ++k) {
      const std::string name = k == 1 ? base : base + std::to_string(k);
      if (!d.params.find("POINT", name)) break;
      const auto part = d.params.strings("POINT", name);
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  };
  EXPECT_EQ(all("LABELS"), r.markers.labels);
  EXPECT_EQ(all("DESCRIPTIONS").size(), static_cast<std::size_t>(points));
  EXPECT_EQ(strings(d, "POINT", "UNITS"), std::vector<std::string>{"m"});
  // 10. POINT:Y_SCREEN is the up axis, X_SCREEN another one.
  if (r.declared_up_axis) {
    const auto x = strings(d, "POINT", "X_SCREEN"), y = strings(d, "POINT", "Y_SCREEN");
    ASSERT_EQ(y.size(), 1u);
    ASSERT_EQ(x.size(), 1u);
    EXPECT_EQ(y[0], std::string("+") + static_cast<char>(std::toupper(r.declared_up_axis)));
    EXPECT_NE(x[0][1], y[0][1]);
  } else {
    EXPECT_EQ(d.params.find("POINT", "Y_SCREEN"), nullptr);
  }
  // 11. EVENT: USED entries in LABELS, CONTEXTS, DESCRIPTIONS, SUBJECTS, ICON_IDS, GENERIC_FLAGS;
  //     TIMES is (2, USED) as minutes and seconds.
  const std::size_t n = r.events.size();
  EXPECT_EQ(number(d, "EVENT", "USED"), n);
  if (n > 0) {
    EXPECT_EQ(strings(d, "EVENT", "LABELS").size(), n);
    EXPECT_EQ(strings(d, "EVENT", "CONTEXTS").size(), n);
    EXPECT_EQ(strings(d, "EVENT", "DESCRIPTIONS").size(), n);
    EXPECT_EQ(strings(d, "EVENT", "SUBJECTS").size(), n);
    EXPECT_EQ(d.params.find("EVENT", "ICON_IDS")->numbers.size(), n);
    EXPECT_EQ(d.params.find("EVENT", "GENERIC_FLAGS")->numbers.size(), n);
    const C3dParameter* times = d.params.find("EVENT", "TIMES");
    ASSERT_NE(times, nullptr);
    EXPECT_EQ(times->dims, (std::vector<int>{2, static_cast<int>(n)}));
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_GE(times->numbers[2 * i + 1], 0.0);
      EXPECT_LT(times->numbers[2 * i + 1], 60.0);
      EXPECT_NEAR(times->numbers[2 * i] * 60 + times->numbers[2 * i + 1], r.events[i].time_s, 1e-5);
    }
  }
  // 12. Every event context is one of EVENT_CONTEXT:LABELS; the group's arrays agree.
  const auto contexts = strings(d, "EVENT_CONTEXT", "LABELS");
  EXPECT_EQ(number(d, "EVENT_CONTEXT", "USED"), contexts.size());
  EXPECT_EQ(d.params.find("EVENT_CONTEXT", "ICON_IDS")->numbers.size(), contexts.size());
  EXPECT_EQ(d.params.find("EVENT_CONTEXT", "COLOURS")->numbers.size(), 3 * contexts.size());
  for (const auto& c : d.params.strings("EVENT", "CONTEXTS"))
    EXPECT_NE(std::find(contexts.begin(), contexts.end(), c), contexts.end()) << c;
  // 13. Header events: key 0x3039 in word 150 when there are events, at most 18, same times.
  ASSERT_EQ(h.events.size(), std::min<std::size_t>(n, 18));
  for (std::size_t i = 0; i < h.events.size(); ++i) EXPECT_FLOAT_EQ(h.events[i].time_s, static_cast<float>(r.events[i].time_s));
  EXPECT_EQ(d.bytes[298] | (d.bytes[299] << 8), n > 0 ? C3dHeader::event_key : 0);
  // 14. The data section holds every frame: 4 floats per point, from DATA_START, in whole blocks.
  const std::size_t data = static_cast<std::size_t>(frames) * points * 16;
  EXPECT_EQ(d.bytes.size(), (h.data_start_block - 1) * 512 + (data + 511) / 512 * 512);
  EXPECT_EQ(d.bytes.size() % 512, 0u);
}

/// py-c3d opens the file without a complaint beyond "no analog data" and reads what was written:
/// header and parameters, events, and (with `samples`) every coordinate bit for bit. `j` is what
/// py-c3d read from the file C3dWriter wrote of `r`.
void expectPyC3dRead(const Recording& r, nlohmann::json j, bool samples) {
  const int points = r.markers.markerCount(), frames = r.frameCount();
  EXPECT_EQ(aspace::test::unexpectedWarnings(j), std::vector<std::string>{});
  EXPECT_EQ(j["points"], points);
  EXPECT_EQ(j["frames"], frames);
  EXPECT_EQ(j["first_frame"], r.first_frame);
  EXPECT_EQ(j["last_frame"], r.first_frame + frames - 1);
  EXPECT_EQ(j["frame_numbers"], nlohmann::json::array({r.first_frame, r.first_frame + frames - 1}));
  EXPECT_EQ(j["rate"], r.rate());
  EXPECT_EQ(j["scale"].get<float>(), -0.001f);
  EXPECT_EQ(j["analog_used"], 0);
  EXPECT_EQ(j["analog_rate"], 0.0);
  EXPECT_EQ(j["units"], nlohmann::json::array({"m"}));
  // py-c3d reads POINT:LABELS only, the first 255 labels; the rest are in LABELS2 (C3dReader reads them).
  const std::size_t first_labels = std::min<std::size_t>(points, 255);
  EXPECT_EQ(j["labels"].get<std::vector<std::string>>(),
            std::vector<std::string>(r.markers.labels.begin(), r.markers.labels.begin() + first_labels));
  EXPECT_EQ(j["descriptions"].size(), first_labels);
  if (r.declared_up_axis) {
    const std::string up = std::string("+") + static_cast<char>(std::toupper(r.declared_up_axis));
    ASSERT_TRUE(j["screen"].is_array());
    EXPECT_EQ(j["screen"][1], up);
    EXPECT_NE(j["screen"][0], up);
  } else {
    EXPECT_TRUE(j["screen"].is_null());
  }
  ASSERT_EQ(j["events"].size(), r.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const auto& e = r.events[i];
    EXPECT_EQ(j["events"][i]["label"], e.label) << i;
    EXPECT_EQ(j["events"][i]["context"], e.context) << i;
    EXPECT_EQ(j["events"][i]["description"], e.description.empty() ? e.label : e.description) << i;
    EXPECT_NEAR(j["events"][i]["time_s"].get<double>(), e.time_s, 1e-5) << i;
  }
  // The header's event block: the first 18, labels cut to 4 characters as the format holds them.
  ASSERT_EQ(j["header_events"].size(), std::min<std::size_t>(r.events.size(), 18));
  for (std::size_t i = 0; i < j["header_events"].size(); ++i) {
    EXPECT_EQ(j["header_events"][i]["time_s"].get<float>(), static_cast<float>(r.events[i].time_s)) << i;
    EXPECT_EQ(j["header_events"][i]["label"], r.events[i].label.substr(0, 4)) << i;
  }
  if (!samples) return;
  ASSERT_EQ(j["xyz"].size(), static_cast<std::size_t>(frames) * points * 3);
  ASSERT_EQ(j["invalid"].size(), static_cast<std::size_t>(frames) * points);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < points; ++m) {
      const std::size_t k = static_cast<std::size_t>(f) * points + m;
      ASSERT_EQ(j["invalid"][k] == 1, r.markers.isMissing(f, m)) << "frame " << f << " point " << m;
      if (r.markers.isMissing(f, m)) continue;
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(j["xyz"][3 * k + c].get<double>(), static_cast<float>(r.markers.positions(f, 3 * m + c)))
            << "frame " << f << " point " << m;
    }
}

std::vector<RecordingEvent> gaitEvents() {
  return {{"Foot Strike", "Right", 1.0 + 1 / 60.0, "right heel strike", ""},
          {"Foot Off", "Left", 1.2, "", ""},
          {"Keyframe 1", "General", 1.3, "key-frame 1", ""},
          {"Foot Strike", "Left", 1.55, "left heel strike", ""},
          {"Foot Off", "Right", 1.75, "", ""}};
}

}  // namespace

TEST(C3dConformance, EveryRuleHoldsForZUpYUpXUpAndNoDeclaredAxis) {
  for (char up : {'z', 'y', 'x', '\0'}) {
    SCOPED_TRACE(std::string("up axis ") + (up ? up : '0'));
    expectConformant(walk(60, 12, up, gaitEvents()));
  }
}

TEST(C3dConformance, EveryRuleHoldsWithoutEventsWithManyEventsAndWithManyPoints) {
  expectConformant(walk(10, 3, 'z', {}));
  std::vector<RecordingEvent> many;
  for (int i = 0; i < 255; ++i) many.push_back({"Keyframe " + std::to_string(i % 6 + 1), "General", 1.0 + i * 0.01, "", ""});
  expectConformant(walk(300, 2, 'y', many));  // more than the 18 header events, up to the 255 limit
  expectConformant(walk(5, 300, 'z', gaitEvents()));  // LABELS2 and DESCRIPTIONS2
}

TEST(C3dConformance, EveryRuleHoldsBeyond65535Frames) {
  expectConformant(walk(70000, 1, 'z', gaitEvents()));
}

// The same variants through py-c3d: it asserts rules 2, 3, 4, 6 and 8 when it opens a file and warns
// on 7, 9 and a data section longer than the frames; then every field it reads is compared.
TEST(C3dConformance, PyC3dOpensEveryVariantAndReadsWhatWasWritten) {
  std::vector<Recording> variants;
  for (char up : {'z', 'y', 'x', '\0'}) variants.push_back(walk(60, 12, up, gaitEvents()));
  variants.push_back(walk(10, 3, 'z', {}));
  std::vector<RecordingEvent> many;
  for (int i = 0; i < 255; ++i) many.push_back({"Keyframe " + std::to_string(i % 6 + 1), "General", 1.0 + i * 0.01, "", ""});
  variants.push_back(walk(300, 2, 'y', many));
  variants.push_back(walk(5, 300, 'z', gaitEvents()));
  variants.push_back(walk(70000, 1, 'z', gaitEvents()));  // read without its samples (long)
  const auto dir = std::filesystem::temp_directory_path() / ("aspace_c3d_conformance_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    paths.push_back((dir / (std::to_string(i) + ".c3d")).string());
    const auto bytes = C3dWriter::encode(variants[i]);
    std::ofstream(paths.back(), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  const std::string long_file = paths.back();
  paths.pop_back();
  const auto read = aspace::test::readWithPyC3d(paths, {long_file});
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(read.ok) << read.error;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    SCOPED_TRACE("variant " + std::to_string(i) + ": " + std::to_string(variants[i].frameCount()) + " frames, " +
                 std::to_string(variants[i].markers.markerCount()) + " points, up " +
                 (variants[i].declared_up_axis ? variants[i].declared_up_axis : '0'));
    expectPyC3dRead(variants[i], read.files[i], i + 1 < variants.size());
  }
}

TEST(C3dConformance, MoreEventsThanTheFormatHoldsAreRefusedNotDropped) {
  std::vector<RecordingEvent> too_many(256, {"Keyframe 1", "General", 1.0, "", ""});
  try {
    C3dWriter::encode(walk(10, 2, 'z', too_many));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("256 events, C3D's EVENT group holds 255"), std::string::npos) << e.what();
  }
}

TEST(C3dConformance, ReadsBackFieldByFieldWithTheProjectsReader) {
  const Recording r = walk(60, 12, 'y', gaitEvents());
  const auto bytes = C3dWriter::encode(r);
  const Recording back = C3dReader::read(bytes, "back.c3d");
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  EXPECT_EQ(back.first_frame, r.first_frame);
  EXPECT_EQ(back.rate(), r.rate());
  EXPECT_EQ(back.subject, r.subject);
  EXPECT_EQ(back.declared_up_axis, 'y');
  EXPECT_EQ(back.units, "m");
  ASSERT_EQ(back.markers.labels, r.markers.labels);
  ASSERT_EQ(back.frameCount(), r.frameCount());
  for (int f = 0; f < r.frameCount(); ++f)
    for (int m = 0; m < r.markers.markerCount(); ++m) {
      ASSERT_EQ(back.markers.isMissing(f, m), r.markers.isMissing(f, m)) << f << " " << m;
      if (r.markers.isMissing(f, m)) continue;
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(back.markers.positions(f, 3 * m + c), static_cast<float>(r.markers.positions(f, 3 * m + c)));
    }
  ASSERT_EQ(back.events.size(), r.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    EXPECT_EQ(back.events[i].label, r.events[i].label);
    EXPECT_EQ(back.events[i].context, r.events[i].context);
    EXPECT_EQ(back.events[i].description, r.events[i].description.empty() ? r.events[i].label : r.events[i].description);
    EXPECT_NEAR(back.events[i].time_s, r.events[i].time_s, 1e-5);
  }
}
}  // namespace ASPACE_TEST_FILE
