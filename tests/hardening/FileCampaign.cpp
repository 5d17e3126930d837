// Campaign, model and session files (docs/hardening.md). Models: truncation at many offsets, single
// bit flips (every one refused: the checksum), NaN means, negative eigenvalues, a basis that is not
// orthonormal, another protobuf message, non-regular files; through `aspace model show` and
// `aspace online`. Session files: truncation, 4 KiB zeroed mid-file, sequence jumps of 2^63 and
// 2^64 - 2, non-regular files; through `sessions info [--verify]`, `sessions repair`, `replay --max`
// and `export --c3d/--csv`. Every case is read or refused with "error: FILE: reason".
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "Campaign.h"
#include "analysis/SyntheticGait.h"
#include "common/ModelFileBytes.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/base/Crc32c.h"
#include "aspace/model.pb.h"
#include "aspace/model/ModelFile.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/Topic.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::harden;

namespace {

constexpr long kModelRssKb = 200 * 1024;
constexpr long kSessionRssKb = 300 * 1024;

std::string flipBit(std::string bytes, std::size_t bit) {
  bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
  return bytes;
}

// --- models -----------------------------------------------------------------------------------

/// A real model file's bytes (trained in-process on synthetic strides: the campaign needs a valid
/// file, not a good model).
std::string modelBytes() {
  aspace::testing::SyntheticGait gait;
  aspace::analysis::ActionModelTrainer::Options options;
  options.variant = "lower-body-16";
  aspace::analysis::ActionModelTrainer trainer(options);
  trainer.compute(gait.strides(8));
  EXPECT_EQ(trainer.info(), aspace::analysis::ActionModelTrainer::Status::Ok) << trainer.message();
  return aspace::model::ModelFile::encode(trainer.model());
}

std::string wrap(const aspace::proto::ActionModelFile& f, bool checksum = true) {
  return aspace::testing::modelFileBytes(f, checksum);
}

aspace::proto::ActionModelFile parsed(const std::string& bytes) {
  aspace::proto::ActionModelFile f;
  EXPECT_TRUE(f.ParseFromString(bytes.substr(16)));
  return f;
}

/// `model show`, `model show --json` and `online` (which loads it before binding anything).
CommandRun checkModel(const std::string& klass, const std::string& name, const std::string& path) {
  expectReadOrRefused(klass, name + " show", {"model", "show", path}, {path}, kModelRssKb);
  const CommandRun json = expectReadOrRefused(klass, name + " show --json", {"model", "show", "--json", path}, {path}, kModelRssKb);
  expectReadOrRefused(klass, name + " online",
                      {"online", "--model", path, "--frames", "tcp://127.0.0.1:1", "--frames-state", "-", "--publish",
                       "tcp://127.0.0.1:0", "--state", "-", "--seconds", "0.2", "--quiet"},
                      {path}, kModelRssKb);
  return json;
}

// --- session files ----------------------------------------------------------------------------

struct SessionBase {
  std::string path;
  std::vector<std::uint64_t> frame_offsets;  // record offset of every frame
  std::uint64_t data_end = 0;
};

/// A session file of subject01_walk1 (76 frames) as the recorder writes it. `sequence(k)` gives
/// frame k's sequence number.
SessionBase writeSession(const std::string& path, const std::function<std::uint64_t(int)>& sequence) {
  using namespace aspace;
  SessionBase out{path, {}, 0};
  replay::SessionWriter w(path, replay::WriterOptions{true, false});
  acquisition::FileFrameSource walk(acquisition::TrcReader::read(data("trc/opensim/subject01_walk1.trc")));
  stream::WireCodec codec;
  stream::Envelope env;
  std::int64_t t = 1'000'000'000;
  auto put = [&](auto& message, bool frame) {
    stream::WireCodec::stamp(message);
    const std::string topic = stream::Topic::build(stream::WireCodec::kindOf(message), message.session());
    const std::string payload = message.SerializeAsString();
    EXPECT_EQ(codec.decode(topic, payload, env), stream::DecodeStatus::Ok);
    if (frame) out.frame_offsets.push_back(w.bytesWritten() + w.pendingBytes());
    w.appendMessage(t, topic, payload, env);
  };
  auto info = walk.sessionInfo("walk", false);
  info.set_epoch(7);
  put(info, false);
  for (int k = 0; k < walk.framesPerPass(); ++k) {
    proto::MarkerFrame f;
    walk.fill(k, 0, f);
    f.set_session("walk");
    f.set_epoch(7);
    f.set_sequence(sequence(k));
    put(f, true);
    t += 33'333'333;
    if (k % 20 == 0) w.flush();
  }
  w.flush();
  out.data_end = w.bytesWritten();
  w.close();
  return out;
}

/// Every command on a session file, each on its own copy (repair writes).
void checkSession(const std::string& klass, const std::string& name, const std::string& path, const Scratch& dir) {
  const std::vector<std::string> files{path};
  expectReadOrRefused(klass, name + " info", {"sessions", "info", path}, files, kSessionRssKb);
  expectReadOrRefused(klass, name + " info --json --verify", {"sessions", "info", "--json", "--verify", path}, files,
                      kSessionRssKb);
  const std::string copy = path + ".repair";
  std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
  const CommandRun repaired = expectReadOrRefused(klass, name + " repair", {"sessions", "repair", copy}, {copy}, kSessionRssKb);
  if (repaired.status == 0)  // a repaired file reads without recovery
    expectReadOrRefused(klass, name + " info after repair", {"sessions", "info", copy}, {copy}, kSessionRssKb);
  expectReadOrRefused(klass, name + " replay --max",
                      {"replay", path, "--publish", "tcp://127.0.0.1:0", "--state", "-", "--max", "--wait-subscriber", "0",
                       "--quiet"},
                      files, kSessionRssKb);
  expectReadOrRefused(klass, name + " export --c3d", {"export", path, "--c3d", dir.file("out.c3d")}, files, kSessionRssKb);
  expectReadOrRefused(klass, name + " export --csv", {"export", path, "--csv", dir.file("csv")}, files, kSessionRssKb);
}

}  // namespace

class ModelCampaign : public ::testing::Test {
 protected:
  Scratch dir{"models"};
  std::mt19937_64 rng{seed() + 1};
};

TEST_F(ModelCampaign, Truncation) {
  const std::string good = modelBytes();
  for (std::size_t cut : spread(0, good.size(), count(64, 4), rng)) {
    const std::string path = dir.file("cut" + std::to_string(cut) + ".aspace");
    writeBytes(path, good.substr(0, cut));
    const CommandRun r = checkModel("model truncation", "cut at " + std::to_string(cut), path);
    EXPECT_EQ(r.status, 1) << "a truncated model loaded: cut at " << cut;
  }
}

TEST_F(ModelCampaign, EveryBitFlipIsRefused) {
  // Before the checksum, 11 of 20 flipped models loaded (some with a wrong mean or basis).
  const std::string good = modelBytes();
  int loaded = 0;
  for (int i = 0; i < count(20, 4); ++i) {
    const std::size_t bit = rng() % (good.size() * 8);
    const std::string path = dir.file("flip" + std::to_string(bit) + ".aspace");
    writeBytes(path, flipBit(good, bit));
    const CommandRun r = checkModel("model bit flip", "bit " + std::to_string(bit), path);
    if (r.status == 0) ++loaded;
    EXPECT_NE(r.err.find("error: " + path + ": "), std::string::npos) << r.err;
  }
  EXPECT_EQ(loaded, 0);
}

TEST_F(ModelCampaign, ContentsThatParseButAreWrongAreRefusedNamingTheField) {
  const aspace::proto::ActionModelFile file = parsed(modelBytes());
  struct Bad {
    std::string name, expected;
    std::function<void(aspace::proto::ActionModelFile&)> edit;
  };
  const std::vector<Bad> cases = {
      {"NaN mean", "mean: expected finite values", [](auto& f) { f.set_mean(3, std::nan("")); }},
      {"inf eigenvector", "eigenvectors: expected finite values",
       [](auto& f) { f.mutable_eigenvectors()->set_values(5, INFINITY); }},
      {"negative eigenvalue", "eigenvalues[2]: expected >= 0", [](auto& f) { f.set_eigenvalues(2, -0.25); }},
      {"zero retained eigenvalue", "eigenvalues[0]: expected > 0",
       [](auto& f) {
         for (int k = 0; k < f.eigenvalues_size(); ++k) f.set_eigenvalues(k, 0.0);
       }},
      {"basis not orthonormal", "eigenvectors: expected an orthonormal basis",
       [](auto& f) { f.mutable_eigenvectors()->set_values(0, 3.0); }},
      {"key-frame phase 7", "key_frames[0]: expected p and arc in [0, 1)", [](auto& f) { f.mutable_key_frames(0)->set_p(7); }},
      {"NaN manifold", "mean_manifold: expected finite values",
       [](auto& f) { f.mutable_mean_manifold()->set_values(1, std::nan("")); }},
  };
  for (const auto& c : cases) {
    auto f = file;
    c.edit(f);
    const std::string path = dir.file("bad.aspace");
    writeBytes(path, wrap(f));
    const CommandRun r = checkModel("model contents", c.name, path);
    EXPECT_EQ(r.status, 1) << c.name;
    EXPECT_NE(r.err.find("error: " + path + ": " + c.expected), std::string::npos) << c.name << ": " << r.err;
  }
}

TEST_F(ModelCampaign, OtherMessagesAndNonRegularFilesAreRefused) {
  // Another protobuf message with a valid header and checksum; a bare payload; a session file.
  aspace::proto::SessionInfo info;
  info.set_session("walk");
  info.add_labels("LASI");
  info.set_rate_hz(30);
  const std::string payload = info.SerializeAsString();
  std::string other("ASPCMODL", 8);
  const std::uint32_t crc = aspace::base::Crc32c::of(payload);
  std::string sealed = payload + "\xB5\x01";
  for (int b = 0; b < 4; ++b) sealed.push_back(static_cast<char>((crc >> (8 * b)) & 0xff));
  for (int b = 0; b < 8; ++b) other.push_back(static_cast<char>((std::uint64_t(sealed.size()) >> (8 * b)) & 0xff));
  writeBytes(dir.file("other.aspace"), other + sealed);
  writeBytes(dir.file("bare.aspace"), payload);
  writeSession(dir.file("session.aspace"), [](int k) { return std::uint64_t(k); });
  for (const char* name : {"other.aspace", "bare.aspace", "session.aspace"}) {
    const CommandRun r = checkModel("model other type", name, dir.file(name));
    EXPECT_EQ(r.status, 1) << name;
  }
  const std::string fifo = dir.file("fifo.aspace"), zero = dir.file("zero.aspace"), folder = dir.file("folder.aspace");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", zero);
  std::filesystem::create_directory(folder);
  for (const auto& path : {fifo, zero, folder}) {
    const CommandRun r = expectReadOrRefused("non-regular file", path, {"model", "show", path}, {path}, kModelRssKb, 5.0);
    EXPECT_NE(r.err.find("expected a regular file"), std::string::npos) << r.err;
  }
}

TEST_F(ModelCampaign, FilesOfOlderMinorVersionsStillLoad) {
  // Model files 1.2 and 1.3 had no checksum: such files must keep loading.
  auto f = parsed(modelBytes());
  const std::string path = dir.file("old.aspace");
  for (int minor : {2, 3}) {
    f.mutable_version()->set_minor(minor);
    writeBytes(path, wrap(f, false));
    const CommandRun r = checkModel("model older minor", "1." + std::to_string(minor) + " without checksum", path);
    EXPECT_EQ(r.status, 0) << r.err;
  }
  // A 1.4 file without its checksum is damaged.
  f.mutable_version()->set_minor(4);
  writeBytes(path, wrap(f, false));
  const CommandRun bad = run({"model", "show", path});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("checksum missing"), std::string::npos) << bad.err;
}

class SessionCampaign : public ::testing::Test {
 protected:
  Scratch dir{"sessions"};
  std::mt19937_64 rng{seed() + 2};
};

TEST_F(SessionCampaign, Truncation) {
  const SessionBase base = writeSession(dir.file("walk.asr"), [](int k) { return std::uint64_t(k); });
  const std::string bytes = readBytes(base.path);
  {
    // Cut just after the SessionInfo: no frames at all. Before: export said "export: error: F: ...",
    // the summary's prefix written before the exporter threw.
    const std::string path = dir.file("info-only.asr");
    writeBytes(path, bytes.substr(0, base.frame_offsets[0]));
    checkSession("session truncation", "SessionInfo only", path, dir);
    const CommandRun c3d = run({"export", path, "--c3d", dir.file("none.c3d")});
    EXPECT_EQ(c3d.status, 1);
    EXPECT_NE(c3d.err.find("error: " + path + ": no marker frames recorded"), std::string::npos) << c3d.err;
    EXPECT_EQ(c3d.err.find("export: error"), std::string::npos) << c3d.err;
  }
  for (std::size_t cut : spread(0, bytes.size(), count(64, 2), rng)) {
    const std::string path = dir.file("cut.asr");
    writeBytes(path, bytes.substr(0, cut));
    checkSession("session truncation", "cut at " + std::to_string(cut), path, dir);
  }
}

TEST_F(SessionCampaign, MidFileZeroingIsFoundByVerifyAndRepair) {
  // Before: 4 KiB zeroed in a cleanly closed file passed --verify, replay and export dropped its
  // frames silently and repair said "already clean".
  const SessionBase base = writeSession(dir.file("walk.asr"), [](int k) { return std::uint64_t(k); });
  const std::string bytes = readBytes(base.path);
  for (std::size_t at : spread(base.frame_offsets[2], base.data_end - 4096, count(8, 2), rng)) {
    std::string damaged = bytes;
    std::fill(damaged.begin() + static_cast<std::ptrdiff_t>(at), damaged.begin() + static_cast<std::ptrdiff_t>(at + 4096), '\0');
    const std::string path = dir.file("zeroed.asr");
    writeBytes(path, damaged);
    checkSession("session mid-file zeroing", "4 KiB at " + std::to_string(at), path, dir);
    const CommandRun verify = run({"sessions", "info", "--verify", path});
    EXPECT_EQ(verify.status, 1) << verify.err;
    EXPECT_NE(verify.err.find("error: " + path + ": 1 corrupt record(s)"), std::string::npos) << verify.err;
    const CommandRun repair = run({"sessions", "repair", path});
    EXPECT_EQ(repair.status, 0) << repair.err;
    EXPECT_NE(repair.out.find("corrupt records: 1 ("), std::string::npos) << repair.out;
    const CommandRun info = run({"sessions", "info", path});
    EXPECT_NE(info.out.find("corrupt records skipped (found by repair): 1"), std::string::npos) << info.out;
    const CommandRun exported = run({"export", path, "--csv", dir.file("csv")});
    EXPECT_EQ(exported.status, 0) << exported.err;
    EXPECT_NE(exported.err.find("corrupt record(s) skipped"), std::string::npos) << exported.err;
  }
}

TEST_F(SessionCampaign, SequenceJumpsOf2To63And2To64Minus2) {
  // Before: export --c3d crashed on a jump of 2^63 or more (the row count wrapped negative).
  for (std::uint64_t jump : {1ull << 63, ~0ull - 1}) {
    for (bool lasting : {false, true}) {
      // One frame with the jumped number (forged), or the rest of the run continuing from it.
      const std::string path = dir.file("jump.asr");
      writeSession(path, [&](int k) -> std::uint64_t {
        if (k < 38) return k;
        if (!lasting) return k == 38 ? jump : std::uint64_t(k);
        return jump + std::uint64_t(k - 38);
      });
      const std::string name = std::to_string(jump) + (lasting ? " lasting" : " once");
      if (full() || (jump == ~0ull - 1 && !lasting)) checkSession("session sequence jump", name, path, dir);
      const CommandRun c3d = run({"export", path, "--c3d", dir.file("jump.c3d")});
      EXPECT_TRUE(c3d.status == 0 || c3d.err.find("error: " + path + ": ") != std::string::npos) << c3d.err;
      if (!lasting) {  // the forged number is skipped; the genuine frames are rows, 38 a gap (never sent)
        EXPECT_EQ(c3d.status, 0) << c3d.err;
        EXPECT_NE(c3d.err.find("76 frames"), std::string::npos) << c3d.err;
        EXPECT_NE(c3d.err.find("1 frames with an implausible sequence number skipped"), std::string::npos) << c3d.err;
        EXPECT_NE(c3d.err.find("1 of 76 rows have no recorded frame"), std::string::npos) << c3d.err;
      }
    }
  }
}

TEST_F(SessionCampaign, NonRegularFilesAreRefusedAtOnce) {
  const std::string fifo = dir.file("fifo.asr"), zero = dir.file("zero.asr"), folder = dir.file("folder.asr");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", zero);
  std::filesystem::create_directory(folder);
  for (const auto& path : {fifo, zero, folder})
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"sessions", "info", path}, std::vector<std::string>{"sessions", "repair", path},
          std::vector<std::string>{"export", path, "--csv", dir.file("csv")}}) {
      const CommandRun r = expectReadOrRefused("non-regular file", path + " " + args[0], args, {path}, kSessionRssKb, 5.0);
      EXPECT_EQ(r.status, 1);
    }
}
}  // namespace ASPACE_TEST_FILE
