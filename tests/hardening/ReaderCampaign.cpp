// Campaign, recordings (docs/hardening.md): for each reader (C3D, TRC, AMC, ASF, BVH), real files
// from data/ truncated at many offsets, with single bits flipped, with absurd header fields (rates
// 0, 1e-6, 1e30, NaN; counts 0, 2^31; pointers past the end), as non-regular files (/dev/zero, a
// FIFO, a directory) and with labels that are not UTF-8. Each case goes through the real binary:
// `aspace inspect --json` and `aspace capture --max`; each must read the file or refuse it with
// "error: FILE: reason" — no crash, no hang, bounded memory — and what is read must be valid JSON
// and valid wire messages.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "Campaign.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/stream/WireCodec.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::harden;

namespace {

constexpr long kReaderRssKb = 300 * 1024;  // stated in docs/hardening.md; measured far below

/// A recording to corrupt: the file the commands are given, and any file it needs beside it.
struct Base {
  std::string klass;  // c3d, trc, amc, asf, bvh
  std::string main;   // path given to the commands
  std::string target; // the file corrupted (the ASF for the asf class)
  std::vector<std::string> companions;  // other files of the case (the ASF of an AMC)
};

std::string firstLines(const std::string& text, std::size_t lines) {
  std::size_t at = 0;
  for (std::size_t i = 0; i < lines && at != std::string::npos; ++i) at = text.find('\n', at + 1);
  return at == std::string::npos ? text : text.substr(0, at + 1);
}

/// The campaign's base files in `dir`, cut to a few seconds so each case runs quickly.
std::vector<Base> bases(const Scratch& dir) {
  std::vector<Base> out;
  writeBytes(dir.file("int.c3d"), readBytes(data("c3d/c3d.org/sample02/pc_int.c3d")));
  writeBytes(dir.file("float.c3d"), readBytes(data("c3d/ezc3d/Optotrak.c3d")));
  out.push_back({"c3d", dir.file("int.c3d"), dir.file("int.c3d"), {}});
  out.push_back({"c3d", dir.file("float.c3d"), dir.file("float.c3d"), {}});
  // TRC: header + 120 rows (NumFrames is then wrong: a warning, itself part of what is read).
  writeBytes(dir.file("walk.trc"), firstLines(readBytes(data("trc/opensim/walk_free_01.trc")), 125));
  out.push_back({"trc", dir.file("walk.trc"), dir.file("walk.trc"), {}});
  // AMC + ASF: CMU subject 02, header + 60 frames (30 lines each).
  writeBytes(dir.file("02.asf"), readBytes(data("amc/cmu/02.asf")));
  writeBytes(dir.file("02_01.amc"), firstLines(readBytes(data("amc/cmu/02_01.amc")), 3 + 60 * 30));
  out.push_back({"amc", dir.file("02_01.amc"), dir.file("02_01.amc"), {dir.file("02.asf")}});
  out.push_back({"asf", dir.file("02_01.amc"), dir.file("02.asf"), {dir.file("02.asf")}});
  // BVH: the hierarchy and 60 frames.
  const std::string bvh = readBytes(data("bvh/cmu/131_01.bvh"));
  const std::size_t motion = bvh.find("MOTION");
  const std::size_t rows = bvh.find('\n', bvh.find("Frame Time:", motion)) + 1;
  std::string cut = bvh.substr(0, motion) + "MOTION\nFrames: 60\n" +
                    bvh.substr(bvh.find("Frame Time:", motion), rows - bvh.find("Frame Time:", motion));
  std::size_t at = rows;
  for (int i = 0; i < 60; ++i) at = bvh.find('\n', at) + 1;
  cut += bvh.substr(rows, at - rows);
  writeBytes(dir.file("walk.bvh"), cut);
  out.push_back({"bvh", dir.file("walk.bvh"), dir.file("walk.bvh"), {}});
  return out;
}

/// Runs both commands on a case. The target may be the ASF: either file may be named.
void check(const std::string& klass, const std::string& name, const Base& b, bool expect_utf8_replacement = false) {
  std::vector<std::string> files{b.main, b.target};
  for (const auto& c : b.companions) files.push_back(c);
  const CommandRun inspect = expectReadOrRefused(klass, name + " inspect", {"inspect", "--json", b.main}, files, kReaderRssKb);
  if (inspect.status == 0) {
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(inspect.out)) << klass << " / " << name << ": inspect --json is not JSON";
    if (expect_utf8_replacement) {
      EXPECT_NE(inspect.out.find("\xEF\xBF\xBD"), std::string::npos) << name << ": no U+FFFD in " << inspect.out.substr(0, 400);
      EXPECT_NE(inspect.out.find("not UTF-8"), std::string::npos) << name << ": no warning";
    }
  }
  expectReadOrRefused(klass, name + " capture",
                      {"capture", b.main, "--publish", "tcp://127.0.0.1:0", "--no-state", "--max", "--quiet"}, files,
                      kReaderRssKb);
  // What a reader accepts must travel: the SessionInfo and a frame parse on the other side.
  try {
    const auto rec = aspace::acquisition::readRecording(b.main);
    const aspace::acquisition::FileFrameSource source(rec, 30.0);
    auto info = source.sessionInfo("s", false);
    aspace::stream::WireCodec::stamp(info);
    aspace::stream::WireCodec codec;
    aspace::stream::Envelope envelope;
    EXPECT_EQ(codec.decode("session/s", info.SerializeAsString(), envelope), aspace::stream::DecodeStatus::Ok)
        << klass << " / " << name << ": " << codec.lastError();
  } catch (const aspace::acquisition::ReadError&) {
  } catch (const std::invalid_argument&) {  // FileFrameSource: nothing to replay, or a rate it cannot resample
  }
}

std::string flipBit(std::string bytes, std::size_t bit) {
  bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
  return bytes;
}

/// Copies the base's other files and writes `target_bytes` as its target; returns the case.
Base variant(const Base& b, const Scratch& dir, const std::string& tag, const std::string& target_bytes) {
  Base v = b;
  const auto ext = std::filesystem::path(b.target).extension().string();
  if (b.klass == "asf" || b.klass == "amc") {
    // The AMC finds its skeleton by CMU naming: both files get the case's number.
    const std::string stem = tag;
    const std::string asf = dir.file(stem + ".asf"), amc = dir.file(stem + "_01.amc");
    writeBytes(asf, b.klass == "asf" ? target_bytes : readBytes(b.companions[0]));
    writeBytes(amc, b.klass == "amc" ? target_bytes : readBytes(b.main));
    v.main = amc;
    v.target = b.klass == "asf" ? asf : amc;
    v.companions = {asf};
    return v;
  }
  v.main = v.target = dir.file(tag + ext);
  writeBytes(v.main, target_bytes);
  return v;
}

// --- C3D parameter section, for patching header fields the way a corrupt writer would ---------

std::int16_t i16(const std::string& b, std::size_t at) {
  return static_cast<std::int16_t>(static_cast<std::uint8_t>(b[at]) | (static_cast<std::uint8_t>(b[at + 1]) << 8));
}
void putI16(std::string& b, std::size_t at, std::int16_t v) {
  b[at] = static_cast<char>(v & 0xFF);
  b[at + 1] = static_cast<char>((static_cast<std::uint16_t>(v) >> 8) & 0xFF);
}
void putF32(std::string& b, std::size_t at, float v) { std::memcpy(b.data() + at, &v, 4); }

/// Offset of the data of parameter GROUP:NAME (Intel files), or npos.
std::size_t c3dParameter(const std::string& b, const std::string& group, const std::string& name) {
  const std::size_t start = (static_cast<std::uint8_t>(b[0]) - 1) * 512 + 4;
  std::map<int, std::string> groups;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t pos = start; pos + 4 < b.size();) {
      const int len = std::abs(static_cast<std::int8_t>(b[pos]));
      const int id = static_cast<std::int8_t>(b[pos + 1]);
      if (len == 0) break;
      const std::string n = b.substr(pos + 2, len);
      const std::size_t next_at = pos + 2 + len;
      const auto next = static_cast<std::uint16_t>(i16(b, next_at));
      if (id < 0 && pass == 0) groups[-id] = n;
      if (id > 0 && pass == 1 && groups[id] == group && n == name) {
        const std::size_t dims = static_cast<std::uint8_t>(b[next_at + 3]);
        return next_at + 4 + dims;
      }
      if (next == 0) break;
      pos = next_at + next;
    }
  }
  return std::string::npos;
}

}  // namespace

class ReaderCampaign : public ::testing::Test {
 protected:
  Scratch dir{"readers"};
  std::mt19937_64 rng{seed()};
};

TEST_F(ReaderCampaign, TruncationAtManyOffsets) {
  for (const Base& b : bases(dir)) {
    const std::string bytes = readBytes(b.target);
    const int n = count(64, 2) / (b.klass == "c3d" ? 2 : 1);  // two C3D bases share the class's count
    for (std::size_t cut : spread(0, bytes.size(), n, rng)) {
      const std::string tag = "t" + std::to_string(cut) + b.klass;
      check(b.klass + " truncation", "cut at " + std::to_string(cut), variant(b, dir, tag, bytes.substr(0, cut)));
    }
  }
}

TEST_F(ReaderCampaign, SingleBitFlips) {
  for (const Base& b : bases(dir)) {
    const std::string bytes = readBytes(b.target);
    const int n = count(32, 2) / (b.klass == "c3d" ? 2 : 1);
    for (int i = 0; i < n; ++i) {
      // Half the flips in the header region (where they matter most), half anywhere.
      const std::size_t span = i % 2 == 0 ? std::min<std::size_t>(bytes.size(), 2048) : bytes.size();
      const std::size_t bit = rng() % (span * 8);
      const std::string tag = "f" + std::to_string(bit) + b.klass;
      check(b.klass + " bit flip", "bit " + std::to_string(bit), variant(b, dir, tag, flipBit(bytes, bit)));
    }
  }
}

TEST_F(ReaderCampaign, AbsurdHeaderFields) {
  const auto all = bases(dir);
  auto base = [&](const std::string& klass) {
    for (const auto& b : all)
      if (b.klass == klass) return b;
    return all[0];
  };
  int n = 0;
  // The short form (CI) takes every third case; the rates capture cannot resample are all in
  // CaptureRefusesRatesItCannotResample either way.
  int seen = 0;
  auto taken = [&] { return full() || seen++ % 3 == 0; };
  auto textCase = [&](const std::string& klass, const std::string& what, const std::string& from, const std::string& to) {
    if (!taken()) return;
    const Base b = base(klass);
    std::string text = readBytes(b.target);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << klass << ": '" << from << "' not in the base file";
    text.replace(at, from.size(), to);
    check(klass + " absurd field", what, variant(b, dir, "a" + std::to_string(n++) + klass, text));
  };
  // TRC: DataRate and the counts on header line 3.
  for (const char* rate : {"0", "1e-6", "1e30", "nan", "0.5", "2e5"})
    textCase("trc", std::string("DataRate ") + rate, "60.00\t60.00\t", std::string(rate) + "\t60.00\t");
  textCase("trc", "NumFrames 2^31", "       900\t41", "2147483648\t41");
  textCase("trc", "NumFrames 0", "       900\t41", "0\t41");
  textCase("trc", "NumMarkers 2^31", "\t41\tmm", "\t2147483648\tmm");
  textCase("trc", "NumMarkers 0", "\t41\tmm", "\t0\tmm");
  // BVH: Frame Time (the rate is its inverse) and Frames.
  for (const char* t : {"0", "1e-6", "1e30", "nan", "1e-300", "-0.01"})
    textCase("bvh", std::string("Frame Time ") + t, "Frame Time: .0083333", std::string("Frame Time: ") + t);
  textCase("bvh", "Frames 2^31", "Frames: 60", "Frames: 2147483648");
  textCase("bvh", "Frames 0", "Frames: 60", "Frames: 0");
  // AMC (CRLF line ends): a rate line and frame numbers.
  for (const char* rate : {"0", "1e-6", "1e30", "nan", "0.5"})
    textCase("amc", std::string("rate ") + rate, ":DEGREES\r\n", std::string(":DEGREES\r\n:SAMPLES-PER-SECOND ") + rate + "\r\n");
  textCase("amc", "frame number 2^31", ":DEGREES\r\n1\r\n", ":DEGREES\r\n2147483648\r\n");
  textCase("amc", "frame number 0", ":DEGREES\r\n1\r\n", ":DEGREES\r\n0\r\n");
  // ASF: units, lengths and the root.
  textCase("asf", "length unit 0", "  length 0.45", "  length 0");
  textCase("asf", "length unit 1e30", "  length 0.45", "  length 1e30");
  textCase("asf", "bone length nan", "length 2.52691", "length nan");
  textCase("asf", "bone length 1e300", "length 2.52691", "length 1e300");
  textCase("asf", "root position 1e30", "position 0 0 0", "position 1e30 0 0");
  // C3D: POINT:RATE and the header rate; frame counts; point count; block pointers.
  for (const Base& b : all) {
    if (b.klass != "c3d") continue;
    const std::string bytes = readBytes(b.target);
    const std::size_t rate_at = c3dParameter(bytes, "POINT", "RATE");
    ASSERT_NE(rate_at, std::string::npos) << b.target;
    for (float rate : {0.0f, 1e-6f, 1e30f, std::numeric_limits<float>::quiet_NaN(), 2e5f, 0.5f}) {
      if (!taken()) continue;
      std::string v = bytes;
      putF32(v, rate_at, rate);
      putF32(v, 20, rate);  // header words 11-12
      check("c3d absurd field", "POINT:RATE " + std::to_string(rate), variant(b, dir, "a" + std::to_string(n++), v));
    }
    if (taken()) {
      std::string v = bytes;  // last frame 65535 and LONG_FRAMES-like count 2^31 through POINT:FRAMES
      putI16(v, 8, -1);
      const std::size_t frames_at = c3dParameter(bytes, "POINT", "FRAMES");
      if (frames_at != std::string::npos) putI16(v, frames_at, -1);
      check("c3d absurd field", "frames 65535", variant(b, dir, "a" + std::to_string(n++), v));
    }
    if (taken()) {
      std::string v = bytes;  // first frame after last: no frames
      putI16(v, 6, 500);
      putI16(v, 8, 10);
      check("c3d absurd field", "frames 0", variant(b, dir, "a" + std::to_string(n++), v));
    }
    if (taken()) {
      std::string v = bytes;
      putI16(v, 2, 0);  // no points
      check("c3d absurd field", "points 0", variant(b, dir, "a" + std::to_string(n++), v));
    }
    if (taken()) {
      std::string v = bytes;
      putI16(v, 2, 32767);  // 2^15 - 1 points: far more than the file holds
      check("c3d absurd field", "points 32767", variant(b, dir, "a" + std::to_string(n++), v));
    }
    if (taken()) {
      std::string v = bytes;
      v[0] = static_cast<char>(250);  // parameter block past the end
      check("c3d absurd field", "parameter block 250", variant(b, dir, "a" + std::to_string(n++), v));
    }
    if (taken()) {
      std::string v = bytes;
      putI16(v, 16, 32000);  // data start block past the end
      const std::size_t ds = c3dParameter(bytes, "POINT", "DATA_START");
      if (ds != std::string::npos) putI16(v, ds, 32000);
      check("c3d absurd field", "data start 32000", variant(b, dir, "a" + std::to_string(n++), v));
    }
  }
}

TEST_F(ReaderCampaign, NonRegularFilesAreRefusedAtOnce) {
  for (const std::string ext : {".c3d", ".trc", ".amc", ".bvh"}) {
    const std::string zero = dir.file("zero" + ext), fifo = dir.file("fifo" + ext), folder = dir.file("folder" + ext);
    std::filesystem::create_symlink("/dev/zero", zero);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::filesystem::create_directory(folder);
    for (const auto& path : {zero, fifo, folder}) {
      std::vector<std::vector<std::string>> commands{
          {"inspect", path}, {"capture", path, "--publish", "tcp://127.0.0.1:0", "--no-state", "--max"}};
      if (full()) commands.push_back({"inspect", "--json", path});
      for (const auto& args : commands) {
        const CommandRun r = expectReadOrRefused("non-regular file", path + " " + args[0], args, {path}, kReaderRssKb, 5.0);
        EXPECT_EQ(r.status, 1) << path << ": " << r.err;
        EXPECT_NE(r.err.find("expected a regular file"), std::string::npos) << r.err;
      }
    }
  }
  // The skeleton of an AMC as a FIFO: the AMC is fine, its ASF is not a file.
  writeBytes(dir.file("05_01.amc"), firstLines(readBytes(data("amc/cmu/02_01.amc")), 63));
  ASSERT_EQ(::mkfifo(dir.file("05.asf").c_str(), 0600), 0);
  const CommandRun r = expectReadOrRefused("non-regular file", "ASF FIFO", {"inspect", dir.file("05_01.amc")},
                                    {dir.file("05.asf"), dir.file("05_01.amc")}, kReaderRssKb, 5.0);
  EXPECT_EQ(r.status, 1);
}

TEST_F(ReaderCampaign, LabelsThatAreNotUtf8AreReplacedAndWarned) {
  const auto all = bases(dir);
  int n = 0;
  for (const Base& b : all) {
    std::string bytes = readBytes(b.target);
    if (b.klass == "trc") {
      const std::size_t line4 = bytes.find("Frame#");
      const std::size_t label = bytes.find('\t', bytes.find('\t', line4) + 1) + 1;  // the first marker label
      bytes.insert(label + 1, "\xFF\xFE");
    } else if (b.klass == "bvh") {
      bytes.replace(bytes.find("Hips"), 4, "Hi\xC3\x28ps");  // an ill-formed 2-byte sequence
    } else if (b.klass == "amc" || b.klass == "asf") {
      // A bone renamed in both files (so the AMC still matches its skeleton), with a stray byte.
      std::string asf = readBytes(b.companions[0]), amc = readBytes(b.main);
      for (std::string* t : {&asf, &amc})
        for (std::size_t at = t->find("lfemur"); at != std::string::npos; at = t->find("lfemur", at + 8))
          t->replace(at, 6, "lfe\xE9mur");  // Latin-1 é
      const std::string tag = "u" + std::to_string(n++);
      writeBytes(dir.file(tag + ".asf"), asf);
      writeBytes(dir.file(tag + "_01.amc"), amc);
      Base v{b.klass, dir.file(tag + "_01.amc"), dir.file(tag + "_01.amc"), {dir.file(tag + ".asf")}};
      check(b.klass + " labels not UTF-8", "lfemur", v, true);
      continue;
    } else if (b.klass == "c3d") {
      const std::size_t labels = c3dParameter(bytes, "POINT", "LABELS");
      ASSERT_NE(labels, std::string::npos);
      bytes[labels + 1] = '\xFF';  // second byte of the first label
      bytes[labels + 2] = '\xC0';
    }
    check(b.klass + " labels not UTF-8", b.target, variant(b, dir, "u" + std::to_string(n++), bytes), true);
  }
}

TEST_F(ReaderCampaign, CaptureRefusesRatesItCannotResample) {
  // Before: `capture` crashed (0 resampled frames, then element 0 read) on each of these.
  const auto all = bases(dir);
  auto withText = [&](const std::string& klass, const std::string& from, const std::string& to) {
    for (const auto& b : all)
      if (b.klass == klass) {
        std::string text = readBytes(b.target);
        text.replace(text.find(from), from.size(), to);
        return variant(b, dir, "rate" + klass + to.substr(0, 12), text).main;
      }
    return std::string();
  };
  std::vector<std::string> files = {withText("trc", "60.00\t60.00\t", "0.5\t60.00\t"),
                                    withText("bvh", "Frame Time: .0083333", "Frame Time: 1e-300")};
  for (const Base& b : all) {
    if (b.target != dir.file("int.c3d")) continue;
    for (float rate : {1e-6f, 2e5f}) {
      std::string bytes = readBytes(b.target);
      putF32(bytes, c3dParameter(bytes, "POINT", "RATE"), rate);
      files.push_back(variant(b, dir, "rate" + std::to_string(rate), bytes).main);
    }
  }
  for (const auto& f : files) {
    const CommandRun r = run({"capture", f, "--publish", "tcp://127.0.0.1:0", "--no-state", "--max", "--quiet"});
    EXPECT_EQ(r.status, 1) << f << ": " << r.err;
    EXPECT_NE(r.err.find("error: " + f + ": recording rate "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("outside 1 Hz - 100 kHz"), std::string::npos) << r.err;
  }
}
}  // namespace ASPACE_TEST_FILE
