// The decoded real traffic against OptiTrack's own NatNet SDK SampleClient, which printed frames
// 162734-162984 of the same session (data/natnet/SampleClient_output.txt): frame id, timestamp,
// timecode, other markers, the rigid body, the labelled markers with their ids and flags, counts of
// skeletons, force plates and devices. Each value is compared as SampleClient printed it (printf
// "%3.2f" of the same float), so a decoder that is off by one float, repeats a frame or shifts a
// field cannot pass. Its latencies depend on the client's clock and are not compared.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <type_traits>
#include <vector>

#include "NatNetTestData.h"
#include "aspace/acquisition/natnet/NatNetDecoder.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition::natnet;

namespace {

struct PrintedFrame {
  long frame = -1;
  std::string timestamp, timecode;
  std::vector<std::string> other;      // "x\ty\tz"
  std::string rigid_body_header;       // "[ID=2  Error=0.00  Valid=1]"
  std::string rigid_body_values;       // "\t0.17\t1.45\t..."
  int skeletons = -1, force_plates = -1, devices = -1;
  std::vector<std::string> labelled;   // everything after "Labeled Marker "
};

// SampleClient's print-out, one record per "FrameID :" line. Lines of other output (its console
// interleaves replies to its requests with frames) are skipped.
std::vector<PrintedFrame> readSampleClient(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<PrintedFrame> out;
  std::string line;
  bool rigid_values_next = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("FrameID : ", 0) == 0) {
      out.emplace_back();
      out.back().frame = std::stol(line.substr(10));
      continue;
    }
    if (out.empty()) continue;
    PrintedFrame& f = out.back();
    if (rigid_values_next && line.rfind("\tx\t", 0) == 0) continue;
    if (rigid_values_next && line.rfind("\t", 0) == 0) {
      f.rigid_body_values = line;
      rigid_values_next = false;
      continue;
    }
    if (line.rfind("Timestamp : ", 0) == 0) f.timestamp = line.substr(12);
    else if (line.rfind("Timecode : ", 0) == 0) f.timecode = line.substr(11);
    else if (line.rfind("Other Marker ", 0) == 0 && line.find(" : ") != std::string::npos)
      f.other.push_back(line.substr(line.find(" : ") + 3));
    else if (line.rfind("Rigid Body [", 0) == 0) {
      f.rigid_body_header = line.substr(11);
      rigid_values_next = true;
    } else if (line.rfind("Skeletons [Count=", 0) == 0) f.skeletons = std::stoi(line.substr(17));
    else if (line.rfind("Force Plate [Count=", 0) == 0) f.force_plates = std::stoi(line.substr(19));
    else if (line.rfind("Device [Count=", 0) == 0) f.devices = std::stoi(line.substr(14));
    else if (line.rfind("Labeled Marker [ModelID=", 0) == 0) f.labelled.push_back(line.substr(15));
  }
  return out;
}

// printf's "%3.2f" as SampleClient's Windows C runtime printed it: the value first cut to 17
// significant digits, then rounded half away from zero. So 1356.1749999999999545 (frame 162741's
// timestamp) prints as 1356.18 there, where glibc, rounding the exact value, prints 1356.17.
std::string fixed2(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.16e", v);  // d.dddddddddddddddde+XX: 17 significant digits
  std::string s = buf;
  const bool negative = s[0] == '-';
  if (negative) s.erase(0, 1);
  const auto e = s.find('e');
  const int point = std::stoi(s.substr(e + 1)) + 1;  // digits before the decimal point
  const std::string digits = s.substr(0, 1) + s.substr(2, e - 2);
  std::string whole, fraction;
  if (point <= 0) {
    whole = "0";
    fraction = std::string(static_cast<std::size_t>(-point), '0') + digits;
  } else if (point >= static_cast<int>(digits.size())) {
    whole = digits + std::string(static_cast<std::size_t>(point) - digits.size(), '0');
  } else {
    whole = digits.substr(0, static_cast<std::size_t>(point));
    fraction = digits.substr(static_cast<std::size_t>(point));
  }
  fraction += "000";
  std::string hundredths = whole + fraction.substr(0, 2);
  if (fraction[2] >= '5') {  // half away from zero
    int i = static_cast<int>(hundredths.size()) - 1;
    while (i >= 0 && hundredths[i] == '9') hundredths[i--] = '0';
    if (i < 0) hundredths.insert(0, "1");
    else ++hundredths[i];
  }
  std::string out = hundredths.substr(0, hundredths.size() - 2);
  while (out.size() > 1 && out[0] == '0') out.erase(0, 1);
  return (negative ? "-" : "") + out + "." + hundredths.substr(hundredths.size() - 2);
}

// SampleClient's format strings with every "%3.2f" (and "%3.2lf") value through fixed2().
std::string format(const char* fmt, auto... values) {
  std::string out;
  std::vector<std::string> args;
  auto one = [&](auto v) {
    if constexpr (std::is_floating_point_v<decltype(v)>) args.push_back(fixed2(static_cast<double>(v)));
    else args.push_back(std::to_string(v));
  };
  (one(values), ...);
  std::size_t next = 0;
  for (const char* p = fmt; *p; ++p) {
    if (*p != '%') {
      out += *p;
      continue;
    }
    // %d, %3.2f, %3.2lf
    while (*p && *p != 'd' && *p != 'f') ++p;
    out += args.at(next++);
  }
  return out;
}

}  // namespace

TEST(NatNetSampleClient, Frames162734To162984MatchOptiTracksPrintOut) {
  const auto printed = readSampleClient(aspace::test::kNatNetDir + "SampleClient_output.txt");
  ASSERT_EQ(printed.size(), 251u);
  EXPECT_EQ(printed.front().frame, 162734);
  EXPECT_EQ(printed.back().frame, 162984);

  const NatNetDecoder decoder(Version(3, 0));
  std::map<long, FrameOfData> decoded;
  for (const auto& d : aspace::test::natnetTraffic()) {
    if (NatNetDecoder::messageId({d.payload.data(), d.payload.size()}) != static_cast<std::uint16_t>(MessageId::FrameOfData))
      continue;
    FrameOfData f;
    decoder.decodeFrame({d.payload.data(), d.payload.size()}, f);
    decoded.emplace(f.frame_number, f);
  }
  int compared = 0;
  for (const PrintedFrame& p : printed) {
    SCOPED_TRACE("frame " + std::to_string(p.frame));
    ASSERT_TRUE(decoded.count(p.frame));
    const FrameOfData& f = decoded.at(p.frame);
    EXPECT_EQ(format("%3.2lf", f.timestamp), p.timestamp);
    // Timecode 0, subframe 0 prints as SMPTE 00:00:00:00 with subframe .0.
    EXPECT_EQ(f.timecode, 0u);
    EXPECT_EQ(f.timecode_subframe, 0u);
    EXPECT_EQ(p.timecode, "00:00:00:00.0");
    ASSERT_EQ(f.other_markers.size(), p.other.size());
    for (std::size_t k = 0; k < p.other.size(); ++k)
      EXPECT_EQ(format("%3.2f\t%3.2f\t%3.2f", f.other_markers[k].x, f.other_markers[k].y, f.other_markers[k].z),
                p.other[k]);
    ASSERT_EQ(f.rigid_bodies.size(), 1u);
    const RigidBodyData& rb = f.rigid_bodies[0];
    EXPECT_EQ(format("[ID=%d  Error=%3.2f  Valid=%d]", rb.id, rb.mean_error, rb.trackingValid() ? 1 : 0),
              p.rigid_body_header);
    EXPECT_EQ(format("\t%3.2f\t%3.2f\t%3.2f\t%3.2f\t%3.2f\t%3.2f\t%3.2f", rb.position.x, rb.position.y, rb.position.z,
                     rb.orientation.x, rb.orientation.y, rb.orientation.z, rb.orientation.w),
              p.rigid_body_values);
    EXPECT_EQ(static_cast<int>(f.skeletons.size()), p.skeletons);
    EXPECT_EQ(static_cast<int>(f.force_plates.size()), p.force_plates);
    EXPECT_EQ(static_cast<int>(f.devices.size()), p.devices);
    ASSERT_EQ(f.labelled_markers.size(), p.labelled.size());
    for (std::size_t k = 0; k < p.labelled.size(); ++k) {
      const LabelledMarker& m = f.labelled_markers[k];
      EXPECT_EQ(format("[ModelID=%d, MarkerID=%d, Occluded=%d, PCSolved=%d, ModelSolved=%d] [size=%3.2f] "
                       "[pos=%3.2f,%3.2f,%3.2f]",
                       m.modelId(), m.markerId(), (m.params & MarkerParams::kOccluded) ? 1 : 0,
                       (m.params & MarkerParams::kPointCloudSolved) ? 1 : 0,
                       (m.params & MarkerParams::kModelSolved) ? 1 : 0, m.size, m.position.x, m.position.y,
                       m.position.z),
                p.labelled[k]);
    }
    ++compared;
  }
  EXPECT_EQ(compared, 251);
}
}  // namespace ASPACE_TEST_FILE
