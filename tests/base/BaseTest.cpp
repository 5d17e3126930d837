// aspace::base: bounded reading of regular files only, UTF-8 checking, CRC-32C check values.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>

#include "aspace/base/Crc32c.h"
#include "aspace/base/RegularFile.h"
#include "aspace/base/Utf8.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::base::Crc32c;
using aspace::base::FileError;
using aspace::base::RegularFile;
using aspace::base::Utf8;

namespace {
std::string reasonOf(const std::string& path, std::uint64_t limit = 1 << 20) {
  try {
    RegularFile::read(path, limit, "test file");
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), path);
    return e.reason();
  }
  return "";
}
}  // namespace

TEST(RegularFile, ReadsARegularFileWhole) {
  const std::string path = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";
  const std::string bytes = RegularFile::read(path, 1 << 30, "recording");
  EXPECT_EQ(bytes.size(), std::filesystem::file_size(path));
  std::ifstream in(path, std::ios::binary);
  std::string expected((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes, expected);
}

TEST(RegularFile, RefusesWhatIsNotARegularFileWithoutBlocking) {
  const auto dir = std::filesystem::temp_directory_path() / ("aspace_base_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "fifo.trc").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO with no writer would block an ordinary open for ever: this must answer at once.
  auto answer = std::async(std::launch::async, [&] { return reasonOf(fifo); });
  ASSERT_EQ(answer.wait_for(std::chrono::seconds(5)), std::future_status::ready) << "open blocked on a FIFO";
  EXPECT_EQ(answer.get(), "is a FIFO (named pipe), expected a regular file");
  EXPECT_EQ(reasonOf("/dev/zero"), "is a character device, expected a regular file");
  EXPECT_EQ(reasonOf(dir.string()), "is a directory, expected a regular file");
  EXPECT_EQ(reasonOf((dir / "absent").string()), "no such file");
  std::filesystem::remove_all(dir);
}

TEST(RegularFile, RefusesAFileAboveTheLimitNamingBothSizes) {
  const std::string path = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";
  const auto size = std::filesystem::file_size(path);
  EXPECT_EQ(reasonOf(path, 1000), std::to_string(size) + " bytes, more than the 1000-byte limit for a test file; refusing to read it");
}

TEST(Utf8, AcceptsWellFormedAndReplacesEachIllFormedSubpart) {
  EXPECT_TRUE(Utf8::isValid("LASI"));
  EXPECT_TRUE(Utf8::isValid("Kn\xC3\xB6" "chel \xE2\x82\xAC \xF0\x9F\x9A\xB6"));  // ö, €, a walker
  for (const char* bad : {"\xFF", "\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82", "\x80"})
    EXPECT_FALSE(Utf8::isValid(bad)) << bad;
  std::string s = "L\xFF" "ASI";
  EXPECT_EQ(Utf8::replaceInvalid(s), 1u);
  EXPECT_EQ(s, "L\xEF\xBF\xBD" "ASI");
  std::string truncated = "A\xE2\x82";  // a cut three-byte sequence is one maximal subpart
  EXPECT_EQ(Utf8::replaceInvalid(truncated), 1u);
  EXPECT_EQ(truncated, "A\xEF\xBF\xBD");
  std::string overlong = "\xC0\xAF";  // two bytes, each ill-formed on its own
  EXPECT_EQ(Utf8::replaceInvalid(overlong), 2u);
  std::string good = "RKNE";
  EXPECT_EQ(Utf8::replaceInvalid(good), 0u);
  EXPECT_EQ(good, "RKNE");
}

TEST(Crc32c, CheckValue) {
  // The CRC-32C check value (RFC 3720, appendix B.4): "123456789" -> 0xE3069283.
  EXPECT_EQ(Crc32c::of(std::string_view("123456789")), 0xE3069283u);
  EXPECT_EQ(Crc32c::extend(Crc32c::of(std::string_view("1234")), "56789", 5), 0xE3069283u);
}
}  // namespace ASPACE_TEST_FILE
