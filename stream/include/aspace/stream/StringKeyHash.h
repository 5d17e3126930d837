#pragma once
// StringKeyHash: a transparent hash for std::string-keyed unordered maps, so they can be searched
// with a std::string_view (the topic's session bytes) without building a std::string per lookup.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace aspace::stream {

struct StringKeyHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view key) const noexcept { return std::hash<std::string_view>{}(key); }
  std::size_t operator()(const std::string& key) const noexcept { return std::hash<std::string_view>{}(key); }
};

}  // namespace aspace::stream
