#pragma once
// Shared helpers of the text readers (TRC, ASF/AMC, BVH): whole-file loading, line splitting that
// keeps 1-based line numbers, tokenising and strict number parsing. Every failure is a ReadError
// naming the file and line, so a reader never has to guess where a bad value came from.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::acquisition {

/// A text split into lines ("\n", "\r\n" or "\r" endings), each with its 1-based line number.
/// Views point into the text given to the constructor, which must outlive the object.
class TextLines {
 public:
  TextLines(std::string_view text, std::string name);

  std::size_t size() const { return lines_.size(); }
  std::string_view line(std::size_t i) const { return lines_[i]; }
  int lineNumber(std::size_t i) const { return static_cast<int>(i) + 1; }
  const std::string& name() const { return name_; }

  /// Throws ReadError("NAME: line N: reason").
  [[noreturn]] void fail(std::size_t i, const std::string& reason) const;
  /// ReadError("NAME: reason") for problems not tied to one line (empty file, truncated ...).
  [[noreturn]] void failFile(const std::string& reason) const;

  /// Fails unless frames x markers samples fit the text: a real file spends at least a byte per
  /// sample, so a larger product means short rows or a corrupt count, and is refused rather
  /// than allocated (a floor of 1e6 samples keeps small legitimate files free of this rule).
  void checkSampleBudget(std::size_t frames, std::size_t markers, std::size_t textBytes) const;

  /// Parses a whole token as a finite double, else fails naming what was found.
  double toDouble(std::size_t i, std::string_view token, std::string_view what) const;
  /// Parses a whole token as an int, else fails.
  long long toInteger(std::size_t i, std::string_view token, std::string_view what) const;

 private:
  std::vector<std::string_view> lines_;
  std::string name_;
};

/// Largest recording (or skeleton, or marker-set) file a reader loads: far above any real trial,
/// so only a corrupt or hostile file meets it.
inline constexpr std::uint64_t kMaxRecordingFileBytes = 4ull << 30;

/// Reads a whole regular file of at most `max_bytes` (base::RegularFile: a FIFO, device or
/// directory is refused, never waited on or read without bound); throws ReadError(path, reason).
std::string readTextFile(const std::string& path, std::uint64_t max_bytes = kMaxRecordingFileBytes,
                         std::string_view what = "recording");
/// Splits on runs of spaces/tabs (and commas when `commas`); no empty tokens.
std::vector<std::string_view> splitWhitespace(std::string_view s);
/// Splits on every tab, keeping empty fields (TRC blanks).
std::vector<std::string_view> splitTabs(std::string_view s);
std::string_view trim(std::string_view s);
/// Case-insensitive ASCII equality.
bool equalsIgnoreCase(std::string_view a, std::string_view b);
/// Quotes a token for an error message, shortened to a readable length.
std::string quoted(std::string_view token);

}  // namespace aspace::acquisition
