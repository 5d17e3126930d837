// McapWriter and McapReader: a round trip of schemas, channels, messages across several chunks,
// attachments and metadata; and damage the reader must refuse naming the byte and the problem
// (a flipped bit in a chunk, in an attachment, in the summary; a truncated file; a compressed chunk).
// The independent check (@mcap/core) is in LiveExportTest.
#include <gtest/gtest.h>

#include <fstream>

#include "ReplayTestSupport.h"
#include "aspace/replay/McapFormat.h"
#include "aspace/replay/McapReader.h"
#include "aspace/replay/McapWriter.h"
#include "aspace/replay/SessionError.h"
#include "aspace/stream/WireSchema.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::ScratchDir;

std::string payload(int i) { return "payload " + std::to_string(i) + std::string(static_cast<std::size_t>(i % 50), 'x'); }

std::string writeSample(const ScratchDir& dir, const std::string& name, std::size_t chunk_bytes = 512) {
  const std::string path = dir.file(name);
  McapWriter::Options options;
  options.chunk_bytes = chunk_bytes;
  McapWriter w(path, options);
  const std::string descriptors = stream::WireSchema::descriptorSet();
  const auto frames = w.addSchema("aspace.proto.MarkerFrame", "protobuf", descriptors);
  const auto events = w.addSchema("aspace.proto.PhaseEvent", "protobuf", descriptors);
  const auto a = w.addChannel(frames, "frames/a", "protobuf", {{"session", "a"}});
  const auto b = w.addChannel(events, "events/a", "protobuf", {});
  w.addMetadata("aspace.session", {{"k", "v"}, {"quote", "\"x\""}});
  w.addAttachment(5, 6, "model.aspace", "application/octet-stream", "MODEL BYTES");
  for (int i = 0; i < 200; ++i) w.addMessage(i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), 1000 + i, 900 + i, payload(i));
  w.finish();
  return path;
}

void expectRefused(const std::string& path, const std::string& what) {
  try {
    McapReader r(path);
    FAIL() << "expected " << what;
  } catch (const SessionError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path + ": MCAP byte ", 0), 0u) << e.what();
  }
}

std::size_t find(const std::string& bytes, const std::string& needle) {
  const auto at = bytes.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return at;
}

TEST(Mcap, WhatIsWrittenIsReadBackInOrderAcrossChunks) {
  ScratchDir dir("mcap");
  const std::string path = writeSample(dir, "a.mcap");
  EXPECT_TRUE(McapReader::isMcap(path));
  McapReader r(path);
  EXPECT_EQ(r.profile(), "");
  EXPECT_EQ(r.library(), "aspace");
  EXPECT_GT(r.chunks(), 5u) << "512-byte chunks";
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).name, "aspace.proto.MarkerFrame");
  EXPECT_EQ(r.schemas().at(1).data, stream::WireSchema::descriptorSet());
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(0).topic, "frames/a");
  EXPECT_EQ(r.channels().at(0).metadata.at("session"), "a");
  ASSERT_EQ(r.messages().size(), 200u);
  for (int i = 0; i < 200; ++i) {
    const auto& m = r.messages()[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.channel, i % 3 == 0 ? 1 : 0);
    EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(m.log_time_ns, 1000u + i);
    EXPECT_EQ(m.publish_time_ns, 900u + i);
    EXPECT_EQ(m.data, payload(i));
  }
  ASSERT_EQ(r.attachments().size(), 1u);
  EXPECT_EQ(r.attachments()[0].data, "MODEL BYTES");
  EXPECT_EQ(r.attachments()[0].create_time_ns, 6u);
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].values.at("quote"), "\"x\"");
}

TEST(Mcap, DamageIsRefusedNamingTheByteAndTheProblem) {
  ScratchDir dir("mcapbad");
  const std::string good = testing::readBytes(writeSample(dir, "good.mcap"));
  auto damaged = [&](const std::string& name, auto change) {
    std::string bytes = good;
    change(bytes);
    testing::writeBytes(dir.file(name), bytes);
    return dir.file(name);
  };
  expectRefused(damaged("chunk.mcap", [&](std::string& b) { b[find(b, payload(20)) + 3] ^= 0x01; }), "chunk CRC");
  expectRefused(damaged("attachment.mcap", [&](std::string& b) { b[find(b, "MODEL BYTES")] ^= 0x20; }), "attachment 'model.aspace' CRC");
  expectRefused(damaged("truncated.mcap", [&](std::string& b) { b.resize(b.size() - 100); }), "no closing magic");
  expectRefused(damaged("summary.mcap", [&](std::string& b) {
    // A byte of the summary (its start is in the footer, 37 bytes from the end): its CRC catches it.
    const auto* footer = reinterpret_cast<const std::uint8_t*>(b.data()) + b.size() - 8 - 29;
    b[McapFormat::load<std::uint64_t>(footer + 9) + 20] ^= 0x01;
  }), "summary CRC");
  expectRefused(damaged("length.mcap", [&](std::string& b) {
    std::size_t pos = sizeof McapFormat::kMagic;  // walk the records to the first chunk
    while (static_cast<McapOp>(b[pos]) != McapOp::Chunk)
      pos += 9 + McapFormat::load<std::uint64_t>(reinterpret_cast<const std::uint8_t*>(b.data()) + pos + 1);
    b[pos + 8] = 0x7F;  // the top byte of its length: an absurd record length
  }), "record declares");
  // A chunk another writer compressed: refused, naming the compression.
  std::string file(McapFormat::kMagic, sizeof McapFormat::kMagic);
  auto record = [&](McapOp op, const std::string& content) {
    file.push_back(static_cast<char>(op));
    McapFormat::put<std::uint64_t>(file, content.size());
    file += content;
  };
  std::string header;
  McapFormat::putString(header, "");
  McapFormat::putString(header, "other");
  record(McapOp::Header, header);
  std::string chunk;
  for (int i = 0; i < 3; ++i) McapFormat::put<std::uint64_t>(chunk, 0);
  McapFormat::put<std::uint32_t>(chunk, 0);
  McapFormat::putString(chunk, "zstd");
  McapFormat::put<std::uint64_t>(chunk, 4);
  chunk += "\x28\xb5\x2f\xfd";
  record(McapOp::Chunk, chunk);
  record(McapOp::DataEnd, std::string(4, '\0'));
  record(McapOp::Footer, std::string(20, '\0'));
  file.append(McapFormat::kMagic, sizeof McapFormat::kMagic);
  testing::writeBytes(dir.file("zstd.mcap"), file);
  expectRefused(dir.file("zstd.mcap"), "chunk compressed with 'zstd'");
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
