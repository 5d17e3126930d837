// Session file format: writer -> reader round trip, footer vs rebuilt summary, torn tails at every
// byte, corrupt records in the middle, bad headers, refusing to overwrite, unwritable paths, disk
// full, repair. Frames are real: data/trc files through the real FileFrameSource.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <nlohmann/json.hpp>

#include "ReplayTestSupport.h"
#include "aspace/replay/SessionError.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/Topic.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::ScratchDir;
using testing::dataFile;

struct Written {
  std::vector<std::string> payloads;  // in write order, frames only
  std::vector<std::uint64_t> offsets; // record offsets of those frames
  std::uint64_t data_end = 0;
};

// Writes SessionInfo + every frame of two real recordings, interleaved as a live bus would carry them.
Written writeRealSession(const std::string& path, WriterOptions options = {}) {
  SessionWriter w(path, options);
  acquisition::FileFrameSource gait(acquisition::TrcReader::read(dataFile("trc/btk/Gait.trc")));
  acquisition::FileFrameSource walk(acquisition::TrcReader::read(dataFile("trc/opensim/subject01_walk1.trc")));
  stream::WireCodec codec;
  stream::Envelope env;
  Written out;
  std::int64_t t = 1'000'000'000;
  auto put = [&](auto& message) {
    stream::WireCodec::stamp(message);
    const std::string topic = stream::Topic::build(stream::WireCodec::kindOf(message), message.session());
    const std::string payload = message.SerializeAsString();
    EXPECT_EQ(codec.decode(topic, payload, env), stream::DecodeStatus::Ok);
    if constexpr (std::is_same_v<std::decay_t<decltype(message)>, proto::MarkerFrame>) {
      out.payloads.push_back(payload);
      out.offsets.push_back(w.bytesWritten() + w.pendingBytes());
    }
    w.appendMessage(t, topic, payload, env);
  };
  auto gi = gait.sessionInfo("gait", false), wi = walk.sessionInfo("walk", false);
  gi.set_epoch(7);
  wi.set_epoch(7);
  put(gi);
  put(wi);
  for (int k = 0; k < std::max(gait.framesPerPass(), walk.framesPerPass()); ++k) {
    for (auto* src : {&gait, &walk}) {
      if (k >= src->framesPerPass()) continue;
      proto::MarkerFrame f;
      src->fill(k, 0, f);
      f.set_session(src == &gait ? "gait" : "walk");
      f.set_sequence(static_cast<std::uint64_t>(k));
      f.set_epoch(7);
      put(f);
    }
    t += 33'333'333;
    if (k % 30 == 0) w.flush();
  }
  w.flush();
  out.data_end = w.bytesWritten();
  w.close();
  return out;
}

TEST(SessionFile, CleanRoundTripKeepsEveryPayloadByteAndCounts) {
  ScratchDir dir("clean");
  const auto written = writeRealSession(dir.file("s.asr"));
  SessionFile f(dir.file("s.asr"));
  EXPECT_TRUE(f.closedCleanly());
  EXPECT_TRUE(f.issues().empty());
  // Gait.trc: 146 frames at 30 Hz; subject01_walk1.trc: 76 (FileFrameSource framesPerPass).
  ASSERT_EQ(f.statistics().sessions().size(), 2u);
  EXPECT_EQ(f.statistics().sessions().at("gait").frames, 146u);
  EXPECT_EQ(f.statistics().sessions().at("walk").frames, 76u);
  EXPECT_EQ(f.statistics().sessions().at("gait").markers, 33u);
  EXPECT_EQ(f.statistics().sessions().at("gait").gaps, 0u);
  EXPECT_EQ(f.statistics().records(), 2u + 146u + 76u);
  EXPECT_EQ(f.dataEnd(), written.data_end);
  std::vector<std::string> frames;
  f.forEach([&](const RecordView& r) {
    std::string_view topic, payload;
    EXPECT_TRUE(SessionFile::splitMessage(r.body, topic, payload));
    if (topic.starts_with("frames/")) frames.emplace_back(payload);
    return true;
  });
  EXPECT_EQ(frames, written.payloads);
  // Receive times step 33.3 ms per frame pair; an entry once >= 250 ms passed: every 8th step
  // (266.7 ms), steps 0, 8, ..., 144 -> 19 entries.
  EXPECT_EQ(f.index().size(), 19u);
  EXPECT_EQ(f.offsetAtOrBefore(0), SessionFile::kFirstRecord);
}

TEST(SessionFile, SummaryRebuiltByScanEqualsTheFootersSummary) {
  ScratchDir dir("rebuild");
  const auto written = writeRealSession(dir.file("s.asr"));
  const std::string bytes = testing::readBytes(dir.file("s.asr"));
  testing::writeBytes(dir.file("cut.asr"), bytes.substr(0, written.data_end));
  SessionFile clean(dir.file("s.asr")), scanned(dir.file("cut.asr"));
  ASSERT_TRUE(clean.closedCleanly());
  ASSERT_FALSE(scanned.closedCleanly());
  EXPECT_EQ(scanned.tornTailBytes(), 0u);
  nlohmann::json a, b;
  clean.statistics().toJson(a);
  scanned.statistics().toJson(b);
  EXPECT_EQ(a.dump(), b.dump());
  ASSERT_EQ(clean.index().size(), scanned.index().size());
  for (std::size_t i = 0; i < clean.index().size(); ++i) EXPECT_EQ(clean.index()[i].offset, scanned.index()[i].offset);
}

TEST(SessionFile, TornTailAtEveryByteOfTheLastRecordsRecoversAllCompleteRecords) {
  ScratchDir dir("torn");
  const auto written = writeRealSession(dir.file("s.asr"));
  const std::string bytes = testing::readBytes(dir.file("s.asr"));
  const std::uint64_t last = written.offsets.back(), before = written.offsets[written.offsets.size() - 3];
  // Every byte of each record head and of the last record's first 64 body bytes; every 11th byte after.
  for (std::uint64_t cut = before; cut < written.data_end; ++cut) {
    const auto rec = *std::prev(std::upper_bound(written.offsets.begin(), written.offsets.end(), cut));
    if (cut - rec > 88 && (cut - rec) % 11 != 0) continue;
    testing::writeBytes(dir.file("cut.asr"), bytes.substr(0, cut));
    SessionFile f(dir.file("cut.asr"));
    // Frames wholly before the cut survive; the record the cut falls in is dropped as a torn tail.
    std::size_t complete = 0;
    for (std::size_t i = 0; i < written.offsets.size(); ++i) {
      const std::uint64_t end = i + 1 < written.offsets.size() ? written.offsets[i + 1] : written.data_end;
      if (end <= cut) ++complete;
    }
    ASSERT_EQ(f.statistics().totalFrames(), complete) << "cut at " << cut;
    const bool on_boundary = std::find(written.offsets.begin(), written.offsets.end(), cut) != written.offsets.end();
    ASSERT_EQ(f.tornTailBytes(), on_boundary ? 0u : cut - *std::prev(std::upper_bound(written.offsets.begin(), written.offsets.end(), cut)))
        << "cut at " << cut;
    if (!on_boundary) {
      ASSERT_EQ(f.issues().size(), 1u);
      EXPECT_NE(f.issues()[0].what.find("torn tail"), std::string::npos);
    }
  }
  EXPECT_GT(written.data_end - last, 500u);  // a frame of 33 markers: cuts covered head, body and CRC bytes
}

TEST(SessionFile, CorruptRecordInTheMiddleIsSkippedAndEverythingAfterStaysReadable) {
  ScratchDir dir("corrupt");
  const auto written = writeRealSession(dir.file("s.asr"));
  std::string bytes = testing::readBytes(dir.file("s.asr"));
  const std::size_t victim = 100;
  // Three kinds of damage: a flipped payload bit, a destroyed sync word, an absurd length.
  const std::vector<std::pair<std::size_t, std::string>> damage = {
      {written.offsets[victim] + 60, "checksum"}, {written.offsets[victim], "sync"}, {written.offsets[victim] + 4, "declares"}};
  for (const auto& [at, expect] : damage) {
    std::string broken = bytes;
    if (expect == "declares") {
      const std::uint32_t huge = 0xFFFFFFF0u;
      std::memcpy(&broken[at], &huge, 4);
    } else {
      broken[at] = static_cast<char>(broken[at] ^ 0x5A);
    }
    // Remove the footer too, so the file is scanned on open (as after a crash).
    testing::writeBytes(dir.file("bad.asr"), broken.substr(0, written.data_end));
    SessionFile f(dir.file("bad.asr"));
    EXPECT_EQ(f.statistics().totalFrames(), written.payloads.size() - 1) << expect;
    ASSERT_EQ(f.issues().size(), 1u) << expect;
    EXPECT_EQ(f.issues()[0].offset, written.offsets[victim]);
    EXPECT_EQ(f.issues()[0].length, written.offsets[victim + 1] - written.offsets[victim]);
    EXPECT_NE(f.issues()[0].what.find(expect), std::string::npos) << f.issues()[0].what;
    EXPECT_EQ(f.corruptRecords(), 1u);
    EXPECT_EQ(f.tornTailBytes(), 0u);
    // With the footer kept, open trusts the summary; verify() finds the same record.
    testing::writeBytes(dir.file("bad2.asr"), broken);
    SessionFile g(dir.file("bad2.asr"));
    EXPECT_TRUE(g.closedCleanly());
    EXPECT_EQ(g.verify(), 1u) << expect;
    std::size_t visited = 0;
    g.forEach([&](const RecordView& r) { visited += r.type == RecordType::Message; return true; });
    EXPECT_EQ(visited, 2 + written.payloads.size() - 1);
  }
}

TEST(SessionFile, BadHeadersGiveClearErrorsNamingTheFile) {
  ScratchDir dir("header");
  writeRealSession(dir.file("s.asr"));
  std::string bytes = testing::readBytes(dir.file("s.asr"));
  auto expectError = [&](const std::string& content, const std::string& needle) {
    testing::writeBytes(dir.file("h.asr"), content);
    try {
      SessionFile f(dir.file("h.asr"));
      ADD_FAILURE() << "no error for " << needle;
    } catch (const SessionError& e) {
      EXPECT_NE(std::string(e.what()).find(dir.file("h.asr")), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("", "found 0 bytes");
  expectError(bytes.substr(0, 20), "found 20 bytes");
  expectError(testing::readBytes(dataFile("c3d/btk/Gait.c3d")), "not an aspace session file");
  std::string damaged = bytes;
  damaged[17] ^= 1;  // created time: covered by the header CRC
  expectError(damaged, "header checksum");
  std::string major = bytes;
  major[8] = 2;
  expectError(major, "header checksum");  // a changed major without a matching CRC is damage
  EXPECT_THROW(SessionFile(dir.file("missing.asr")), SessionError);
}

TEST(SessionWriter, RefusesToOverwriteAndLeavesTheFileUntouched) {
  ScratchDir dir("exists");
  writeRealSession(dir.file("s.asr"));
  const std::string before = testing::readBytes(dir.file("s.asr"));
  try {
    SessionWriter w(dir.file("s.asr"));
    ADD_FAILURE() << "overwrote an existing file";
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("file exists"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::readBytes(dir.file("s.asr")), before);
  {
    SessionWriter w(dir.file("s.asr"), WriterOptions{true, false});  // --force
  }
  SessionFile f(dir.file("s.asr"));
  EXPECT_TRUE(f.closedCleanly());
  EXPECT_EQ(f.statistics().records(), 0u);
}

// One base for the file errors: a session file's error is a base::FileError with the file and the
// reason apart, what() their join; a missing file's reason is the system's.
TEST(SessionFile, ErrorsAreFileErrorsWithFileAndReason) {
  ScratchDir dir("file-error");
  const std::string missing = dir.file("missing.asr");
  try {
    SessionFile f(missing);
    ADD_FAILURE() << "opened a missing file";
  } catch (const aspace::base::FileError& e) {
    EXPECT_NE(dynamic_cast<const SessionError*>(&e), nullptr);
    EXPECT_EQ(e.file(), missing);
    EXPECT_FALSE(e.reason().empty());
    EXPECT_EQ(std::string(e.what()), missing + ": " + e.reason());
  }
}

TEST(SessionWriter, UnwritablePathsAndDiskFullAreClearErrors) {
  ScratchDir dir("unwritable");
  try {
    SessionWriter w(dir.file("no/such/dir/s.asr"));
    ADD_FAILURE();
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create: No such file or directory"), std::string::npos) << e.what();
  }
  try {
    SessionWriter w(dir.file(""));
    ADD_FAILURE();
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  // /dev/full accepts open() and fails every write with ENOSPC.
  try {
    SessionWriter w("/dev/full", WriterOptions{true, true});
    ADD_FAILURE();
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("disk full"), std::string::npos) << e.what();
  }
}

TEST(SessionFile, RepairTruncatesTheTornTailAndMakesTheFileClean) {
  ScratchDir dir("repair");
  const auto written = writeRealSession(dir.file("s.asr"));
  const std::string bytes = testing::readBytes(dir.file("s.asr"));
  const std::uint64_t cut = written.offsets[150] + 77;  // inside frame 150
  testing::writeBytes(dir.file("r.asr"), bytes.substr(0, cut));
  std::uint64_t frames_before = 0;
  {
    SessionFile f(dir.file("r.asr"));
    EXPECT_FALSE(f.closedCleanly());
    frames_before = f.statistics().totalFrames();
    EXPECT_EQ(frames_before, 150u);
  }
  const auto size = SessionFile::repair(dir.file("r.asr")).size;
  EXPECT_EQ(size, std::filesystem::file_size(dir.file("r.asr")));
  SessionFile g(dir.file("r.asr"));
  EXPECT_TRUE(g.closedCleanly());
  EXPECT_EQ(g.statistics().totalFrames(), frames_before);
  EXPECT_EQ(g.dataEnd(), written.offsets[150]);
  EXPECT_EQ(g.verify(), 0u);
}

TEST(SessionFile, AttachmentsRoundTrip) {
  ScratchDir dir("attach");
  const std::string model = testing::readBytes(dataFile("trc/opensim/walk_free_01.trc"));  // any real bytes
  {
    SessionWriter w(dir.file("a.asr"));
    w.appendAttachment(5, SessionFormat::kAttachmentModel, "walk.model", model);
  }
  SessionFile f(dir.file("a.asr"));
  std::string name;
  auto got = f.attachment(SessionFormat::kAttachmentModel, &name);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(name, "walk.model");
  EXPECT_EQ(*got, model);
  ASSERT_EQ(f.statistics().attachments().size(), 1u);
  EXPECT_EQ(f.statistics().attachments()[0].size, model.size());
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

TEST(SessionFile, ZeroedMiddleOfACleanFileIsFoundByVerifyAndRepairedSummary) {
  // Before: a clean footer hid it — verify() found nothing to report up front, repair said "clean".
  ScratchDir dir("zeroed");
  const auto written = writeRealSession(dir.file("z.asr"));
  std::string bytes = testing::readBytes(dir.file("z.asr"));
  const std::uint64_t at = written.offsets[100], end = written.offsets[100] + 4096;
  std::fill(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(end), '\0');
  testing::writeBytes(dir.file("z.asr"), bytes);
  std::uint64_t lost = 0;  // frames whose records begin in the zeroed stretch
  for (std::uint64_t o : written.offsets) lost += o >= at && o < end;
  ASSERT_GT(lost, 3u);
  {
    SessionFile f(dir.file("z.asr"));
    EXPECT_TRUE(f.closedCleanly());  // the footer is intact
    EXPECT_EQ(f.verify(), 1u);
    ASSERT_EQ(f.issues().size(), 1u);
    EXPECT_EQ(f.issues()[0].offset, at);
    EXPECT_EQ(f.corruptRecords(), 1u);
  }
  const auto report = SessionFile::repair(dir.file("z.asr"));
  EXPECT_FALSE(report.was_clean);
  ASSERT_EQ(report.corrupt.size(), 1u);
  EXPECT_EQ(report.corrupt[0].offset, at);
  EXPECT_EQ(report.torn_tail_bytes, 0u);
  SessionFile g(dir.file("z.asr"));
  EXPECT_TRUE(g.closedCleanly());
  EXPECT_EQ(g.statistics().corruptRecords(), 1u);
  EXPECT_EQ(g.statistics().totalFrames(), written.payloads.size() - lost);  // the summary counts what is readable
  EXPECT_EQ(g.verify(), 1u) << "the lost bytes stay lost: verify keeps saying so";
  // A file that checks out is left alone.
  writeRealSession(dir.file("ok.asr"));
  const auto size = std::filesystem::file_size(dir.file("ok.asr"));
  const auto clean = SessionFile::repair(dir.file("ok.asr"));
  EXPECT_TRUE(clean.was_clean);
  EXPECT_EQ(clean.size, size);
  EXPECT_EQ(std::filesystem::file_size(dir.file("ok.asr")), size);
}

TEST(SessionFile, AFifoOrADeviceIsRefusedWithoutBlocking) {
  ScratchDir dir("fifo");
  ASSERT_EQ(::mkfifo(dir.file("f.asr").c_str(), 0600), 0);
  for (const std::string path : {dir.file("f.asr"), std::string("/dev/zero")}) {
    try {
      SessionFile f(path);
      ADD_FAILURE() << path;
    } catch (const SessionError& e) {
      EXPECT_NE(std::string(e.what()).find("expected a regular file"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
