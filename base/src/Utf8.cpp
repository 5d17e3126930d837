#include "aspace/base/Utf8.h"

#include <cstdint>

namespace aspace::base {

namespace {

// Length of the well-formed sequence at text[i] (> 0), or minus the length of its maximal
// ill-formed subpart (< 0): the bytes to replace with one U+FFFD.
int sequenceAt(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  const std::uint8_t b = byte(i);
  if (b < 0x80) return 1;
  int length = 0;
  std::uint8_t lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b >= 0xC2 && b <= 0xDF) length = 2;
  else if (b == 0xE0) length = 3, lo = 0xA0;
  else if (b == 0xED) length = 3, hi = 0x9F;  // no UTF-16 surrogates
  else if (b >= 0xE1 && b <= 0xEF) length = 3;
  else if (b == 0xF0) length = 4, lo = 0x90;
  else if (b >= 0xF1 && b <= 0xF3) length = 4;
  else if (b == 0xF4) length = 4, hi = 0x8F;  // nothing above U+10FFFF
  else return -1;                             // 0x80-0xC1 (continuation, overlong), 0xF5-0xFF
  for (int k = 1; k < length; ++k) {
    if (i + k >= text.size()) return -k;
    const std::uint8_t c = byte(i + k);
    if (k == 1 ? (c < lo || c > hi) : (c < 0x80 || c > 0xBF)) return -k;
  }
  return length;
}

}  // namespace

bool Utf8::isValid(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const int n = sequenceAt(text, i);
    if (n < 0) return false;
    i += static_cast<std::size_t>(n);
  }
  return true;
}

std::size_t Utf8::replaceInvalid(std::string& text) {
  if (isValid(text)) return 0;
  std::string out;
  out.reserve(text.size() + 8);
  std::size_t replaced = 0;
  for (std::size_t i = 0; i < text.size();) {
    const int n = sequenceAt(text, i);
    if (n > 0) {
      out.append(text, i, static_cast<std::size_t>(n));
      i += static_cast<std::size_t>(n);
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
      ++replaced;
      i += static_cast<std::size_t>(-n);
    }
  }
  text.swap(out);
  return replaced;
}

}  // namespace aspace::base
