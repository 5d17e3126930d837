#pragma once
// Utf8: checks that text from a file is well-formed UTF-8 before it reaches protobuf (whose string
// fields must be UTF-8: a receiver cannot parse a message holding anything else) or JSON. Well-formed
// as RFC 3629 defines it: no overlong forms, no surrogates, nothing above U+10FFFF.
#include <cstddef>
#include <string>
#include <string_view>

namespace aspace::base {

struct Utf8 {
  static bool isValid(std::string_view text);
  /// Replaces every ill-formed sequence of `text` with U+FFFD (one per maximal ill-formed subpart,
  /// as the Unicode standard recommends). Returns how many were replaced (0: text unchanged).
  static std::size_t replaceInvalid(std::string& text);
};

}  // namespace aspace::base
