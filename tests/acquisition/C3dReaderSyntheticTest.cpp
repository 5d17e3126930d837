// C3dReader on small files built in memory: the layout cases no bundled recording has (more than
// 255 labels, more than 65535 frames, word-4 codes, minutes in EVENT:TIMES) and corrupt counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/ReadError.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::acquisition::C3dReader;
using aspace::acquisition::ReadError;
using aspace::acquisition::Recording;

namespace {

// Writes Intel C3D files with float or int16 storage. Only what the tests need.
class C3dBuilder {
 public:
  int points = 1;
  int analog_per_frame = 0;
  int first = 1;
  int last = 1;
  float scale = -0.1f;
  float rate = 100.0f;
  int header_events = 0;  // header events "EV0".. at 0.5 s steps
  std::vector<float> samples;  // float storage: per frame, per point x,y,z,w, then analog values
  std::vector<std::int16_t> int_samples;  // int storage, same order

  void group(int id, const std::string& name) { records_.push_back(record(name, static_cast<std::int8_t>(-id), {0})); }
  void integers(int group, const std::string& name, const std::vector<std::int16_t>& v, std::vector<int> dims = {}) {
    std::vector<std::uint8_t> body = {2, static_cast<std::uint8_t>(dims.size())};
    for (int d : dims) body.push_back(static_cast<std::uint8_t>(d));
    for (std::int16_t x : v) {
      body.push_back(static_cast<std::uint8_t>(x & 0xFF));
      body.push_back(static_cast<std::uint8_t>((x >> 8) & 0xFF));
    }
    body.push_back(0);
    records_.push_back(record(name, static_cast<std::int8_t>(group), body));
  }
  void reals(int group, const std::string& name, const std::vector<float>& v, std::vector<int> dims = {}) {
    std::vector<std::uint8_t> body = {4, static_cast<std::uint8_t>(dims.size())};
    for (int d : dims) body.push_back(static_cast<std::uint8_t>(d));
    for (float x : v) appendFloat(body, x);
    body.push_back(0);
    records_.push_back(record(name, static_cast<std::int8_t>(group), body));
  }
  void strings(int group, const std::string& name, const std::vector<std::string>& v, int width) {
    std::vector<std::uint8_t> body = {0xFF, 2, static_cast<std::uint8_t>(width), static_cast<std::uint8_t>(v.size())};
    for (const auto& s : v)
      for (int i = 0; i < width; ++i) body.push_back(i < static_cast<int>(s.size()) ? s[i] : ' ');
    body.push_back(0);
    records_.push_back(record(name, static_cast<std::int8_t>(group), body));
  }
  /// Raw parameter body (for corrupt dimensions).
  void raw(int group, const std::string& name, const std::vector<std::uint8_t>& body) {
    records_.push_back(record(name, static_cast<std::int8_t>(group), body));
  }

  std::vector<std::uint8_t> build() const {
    std::vector<std::uint8_t> params = {1, 0x50, 0, 84};
    for (const auto& r : records_) params.insert(params.end(), r.begin(), r.end());
    params.push_back(0);
    params.push_back(0);
    const std::size_t param_blocks = (params.size() + 511) / 512;
    params.resize(param_blocks * 512);
    params[2] = static_cast<std::uint8_t>(param_blocks);
    std::vector<std::uint8_t> file(512, 0);
    file[0] = 2;
    file[1] = 0x50;
    auto word = [&](int n, int v) {
      file[2 * (n - 1)] = static_cast<std::uint8_t>(v & 0xFF);
      file[2 * (n - 1) + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
    };
    word(2, points);
    word(3, analog_per_frame);
    word(4, first);
    word(5, last);
    std::memcpy(&file[12], &scale, 4);
    word(9, static_cast<int>(2 + param_blocks));
    word(10, analog_per_frame > 0 ? 1 : 0);
    std::memcpy(&file[20], &rate, 4);
    if (header_events > 0) {
      word(150, 0x3039);
      word(151, header_events);
      for (int i = 0; i < header_events; ++i) {
        const float t = 0.5f * static_cast<float>(i + 1);
        std::memcpy(&file[304 + 4 * i], &t, 4);
        const std::string label = "EV" + std::to_string(i);
        for (int k = 0; k < 4; ++k) file[396 + 4 * i + k] = k < static_cast<int>(label.size()) ? label[k] : ' ';
      }
    }
    file.insert(file.end(), params.begin(), params.end());
    if (scale < 0) {
      for (float v : samples) appendFloat(file, v);
    } else {
      for (std::int16_t v : int_samples) {
        file.push_back(static_cast<std::uint8_t>(v & 0xFF));
        file.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
      }
    }
    return file;
  }

 private:
  static void appendFloat(std::vector<std::uint8_t>& out, float x) {
    std::uint8_t b[4];
    std::memcpy(b, &x, 4);
    out.insert(out.end(), b, b + 4);
  }
  static std::vector<std::uint8_t> record(const std::string& name, std::int8_t id, const std::vector<std::uint8_t>& body) {
    std::vector<std::uint8_t> r = {static_cast<std::uint8_t>(name.size()), static_cast<std::uint8_t>(id)};
    for (char c : name) r.push_back(static_cast<std::uint8_t>(c));
    const std::size_t offset = 2 + body.size();
    r.push_back(static_cast<std::uint8_t>(offset & 0xFF));
    r.push_back(static_cast<std::uint8_t>(offset >> 8));
    r.insert(r.end(), body.begin(), body.end());
    return r;
  }
  std::vector<std::vector<std::uint8_t>> records_;
};

constexpr int kPoint = 1, kTrial = 2, kEvent = 3;

C3dBuilder basic(int points, int frames) {
  C3dBuilder b;
  b.points = points;
  b.last = std::min(frames, 65535);
  b.group(kPoint, "POINT");
  b.integers(kPoint, "USED", {static_cast<std::int16_t>(points)});
  b.reals(kPoint, "SCALE", {-0.1f});
  b.reals(kPoint, "RATE", {100.0f});
  b.strings(kPoint, "UNITS", {"mm"}, 2);
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < points; ++m) {
      b.samples.insert(b.samples.end(), {static_cast<float>(f), static_cast<float>(m), 1000.0f, 0.0f});
    }
  return b;
}

Recording readBytes(const std::vector<std::uint8_t>& bytes) { return C3dReader::read(bytes, "synthetic.c3d"); }

bool hasWarning(const Recording& r, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

std::string errorOf(const std::vector<std::uint8_t>& bytes) {
  try {
    readBytes(bytes);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(C3dReaderSynthetic, MoreThan255LabelsSpillIntoLabels2) {
  C3dBuilder b = basic(300, 2);
  std::vector<std::string> first, second;
  for (int i = 0; i < 255; ++i) first.push_back("M" + std::to_string(i));
  for (int i = 255; i < 300; ++i) second.push_back("M" + std::to_string(i));
  b.strings(kPoint, "LABELS", first, 4);
  b.strings(kPoint, "LABELS2", second, 4);
  const Recording r = readBytes(b.build());
  ASSERT_EQ(r.markers.markerCount(), 300);
  EXPECT_EQ(r.markers.labels[254], "M254");
  EXPECT_EQ(r.markers.labels[255], "M255");
  EXPECT_EQ(r.markers.labels[299], "M299");
  EXPECT_DOUBLE_EQ(r.markers.position(1, 299).y(), 0.299);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(C3dReaderSynthetic, FramesAbove65535FromTrialActualFields) {
  C3dBuilder b = basic(1, 70000);
  b.group(kTrial, "TRIAL");
  b.integers(kTrial, "ACTUAL_START_FIELD", {1, 0}, {2});
  b.integers(kTrial, "ACTUAL_END_FIELD", {static_cast<std::int16_t>(70000 - 65536), 1}, {2});
  const Recording r = readBytes(b.build());
  ASSERT_EQ(r.frameCount(), 70000);
  EXPECT_EQ(r.first_frame, 1);
  EXPECT_DOUBLE_EQ(r.markers.position(69999, 0).x(), 69.999);
}

TEST(C3dReaderSynthetic, FramesAbove65535FromLongFramesOrFloatFrames) {
  {
    C3dBuilder b = basic(1, 70000);
    b.reals(kPoint, "LONG_FRAMES", {70000.0f});
    EXPECT_EQ(readBytes(b.build()).frameCount(), 70000);
  }
  {
    C3dBuilder b = basic(1, 70000);
    b.reals(kPoint, "FRAMES", {70000.0f});
    EXPECT_EQ(readBytes(b.build()).frameCount(), 70000);
  }
}

TEST(C3dReaderSynthetic, Header65535WithoutParametersReadsTheFramesPresent) {
  C3dBuilder b = basic(1, 66000);  // header last frame saturates at 65535
  const Recording r = readBytes(b.build());
  EXPECT_EQ(r.frameCount(), 66000);
  EXPECT_TRUE(hasWarning(r, "16-bit limit"));
  EXPECT_DOUBLE_EQ(r.markers.position(65999, 0).x(), 65.999);
}

TEST(C3dReaderSynthetic, FloatWord4IsConvertedToIntegerThenSplit) {
  C3dBuilder b = basic(5, 1);
  b.samples.clear();
  // mask 0x7F, residual 5 -> 0.5 mm; -1; 65535 (0xFFFF, Vicon's invalid); 9999999; residual 200 (byte > 127).
  for (float w : {32517.0f, -1.0f, 65535.0f, 9999999.0f, 200.0f}) b.samples.insert(b.samples.end(), {10.0f, 20.0f, 30.0f, w});
  const Recording r = readBytes(b.build());
  EXPECT_FALSE(r.markers.isMissing(0, 0));
  EXPECT_NEAR(r.markers.residual(0, 0), 0.5e-3, 1e-9);
  EXPECT_TRUE(r.markers.isMissing(0, 1));
  EXPECT_TRUE(r.markers.isMissing(0, 2));
  EXPECT_TRUE(r.markers.isMissing(0, 3));
  EXPECT_FALSE(r.markers.isMissing(0, 4));
  EXPECT_NEAR(r.markers.residual(0, 4), 20.0e-3, 1e-9);
  EXPECT_NEAR(r.markers.position(0, 0).z(), 0.030, 1e-12);
  EXPECT_TRUE(std::isnan(r.markers.position(0, 1).x()));
}

TEST(C3dReaderSynthetic, EventTimesAreMinutesPlusSeconds) {
  C3dBuilder b = basic(1, 2);
  b.group(kEvent, "EVENT");
  b.integers(kEvent, "USED", {2});
  b.strings(kEvent, "LABELS", {"Foot Strike", "Foot Off"}, 11);
  b.strings(kEvent, "CONTEXTS", {"Left", "Right"}, 5);
  b.reals(kEvent, "TIMES", {1.0f, 5.5f, 0.0f, 0.25f}, {2, 2});
  b.header_events = 2;  // ignored: the EVENT group is there
  const Recording r = readBytes(b.build());
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].label, "Foot Strike");
  EXPECT_EQ(r.events[0].context, "Left");
  EXPECT_DOUBLE_EQ(r.events[0].time_s, 65.5);
  EXPECT_DOUBLE_EQ(r.events[1].time_s, 0.25);
}

TEST(C3dReaderSynthetic, HeaderEventsWithoutEventGroup) {
  C3dBuilder b = basic(1, 2);
  b.header_events = 3;
  const Recording r = readBytes(b.build());
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[2].label, "EV2");
  EXPECT_DOUBLE_EQ(r.events[2].time_s, 1.5);
}

TEST(C3dReaderSynthetic, UnitsAreHonoured) {
  C3dBuilder b;
  b.points = 1;
  b.last = 1;
  b.scale = 0.5f;  // int16 storage
  b.group(kPoint, "POINT");
  b.reals(kPoint, "SCALE", {0.5f});
  b.strings(kPoint, "UNITS", {"cm"}, 2);
  b.int_samples = {100, -40, 8, 3};
  const Recording r = readBytes(b.build());
  EXPECT_EQ(r.units, "cm");
  EXPECT_EQ(r.storage, "int");
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).x(), 0.5);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).y(), -0.2);
  EXPECT_NEAR(r.markers.residual(0, 0), 0.015, 1e-9);
}

TEST(C3dReaderSynthetic, CorruptCountsAreBoundedByTheFile) {
  // 65535 points and 65535 analog samples per frame in a 1.5 kB file: no frame fits.
  C3dBuilder b = basic(1, 1);
  b.points = 65535;
  b.analog_per_frame = 65535;
  b.last = 65535;
  const Recording r = readBytes(b.build());
  EXPECT_EQ(r.frameCount(), 0);
  EXPECT_TRUE(hasWarning(r, "file truncated"));
  // A character parameter claiming 255 x 255 x 255 bytes.
  C3dBuilder c = basic(1, 1);
  c.raw(kPoint, "LABELS", {0xFF, 3, 255, 255, 255, 'A', 'B'});
  const Recording rc = readBytes(c.build());
  EXPECT_TRUE(hasWarning(rc, "malformed"));
  EXPECT_EQ(rc.markers.labels[0], "P1");
}

TEST(C3dReaderSynthetic, BadInputsAreClearErrors) {
  std::vector<std::uint8_t> good = basic(1, 1).build();
  EXPECT_NE(errorOf(std::vector<std::uint8_t>(good.begin(), good.begin() + 100)).find("synthetic.c3d: expected a 512-byte"),
            std::string::npos);
  auto bad_magic = good;
  bad_magic[1] = 0x51;
  EXPECT_NE(errorOf(bad_magic).find("expected key 0x50 in byte 2, found 0x51"), std::string::npos);
  auto bad_proc = good;
  bad_proc[512 + 3] = 99;
  EXPECT_NE(errorOf(bad_proc).find("found 99"), std::string::npos);
  auto far_params = good;
  far_params[0] = 200;
  EXPECT_NE(errorOf(far_params).find("parameter section at block 200 lies beyond"), std::string::npos);
  auto far_data = good;
  far_data[16] = 0xFF;
  far_data[17] = 0x7F;
  EXPECT_NE(errorOf(far_data).find("data section at block 32767 lies beyond"), std::string::npos);
}
}  // namespace ASPACE_TEST_FILE
