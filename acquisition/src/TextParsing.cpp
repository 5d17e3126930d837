#include "aspace/acquisition/TextParsing.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "aspace/acquisition/ReadError.h"
#include "aspace/base/RegularFile.h"

namespace aspace::acquisition {

TextLines::TextLines(std::string_view text, std::string name) : name_(std::move(name)) {
  std::size_t start = 0;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      lines_.push_back(text.substr(start, i - start));
      if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  if (start < n) lines_.push_back(text.substr(start));
}

void TextLines::fail(std::size_t i, const std::string& reason) const {
  throw ReadError(name_, "line " + std::to_string(lineNumber(i)) + ": " + reason);
}

void TextLines::failFile(const std::string& reason) const { throw ReadError(name_, reason); }

void TextLines::checkSampleBudget(std::size_t frames, std::size_t markers, std::size_t textBytes) const {
  constexpr std::size_t kFloor = 1000000;
  const std::size_t budget = std::max(kFloor, 4 * textBytes);
  if (markers != 0 && frames > budget / markers)
    failFile(std::to_string(frames) + " frames x " + std::to_string(markers) + " markers is more samples than a " +
             std::to_string(textBytes) + "-byte file can hold; refusing to allocate");
}

double TextLines::toDouble(std::size_t i, std::string_view token, std::string_view what) const {
  token = trim(token);
  // from_chars rejects a leading '+', which some exporters write.
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (digits.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
    fail(i, "expected a number for " + std::string(what) + ", found " + quoted(token));
  return value;
}

long long TextLines::toInteger(std::size_t i, std::string_view token, std::string_view what) const {
  token = trim(token);
  long long value = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (token.empty() || ec != std::errc() || ptr != end)
    fail(i, "expected an integer for " + std::string(what) + ", found " + quoted(token));
  return value;
}

std::string readTextFile(const std::string& path, std::uint64_t max_bytes, std::string_view what) {
  try {
    return base::RegularFile::read(path, max_bytes, what);
  } catch (const base::FileError& e) {
    throw ReadError(e.file(), e.reason());
  }
}

std::vector<std::string_view> splitWhitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::vector<std::string_view> splitTabs(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == '\t') {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += std::isprint(c) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMax) out += "...";
  return out + "\"";
}

}  // namespace aspace::acquisition
