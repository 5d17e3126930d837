#include "aspace/stream/Shard.h"

#include <charconv>
#include <stdexcept>

namespace aspace::stream {

Shard Shard::parse(std::string_view text) {
  Shard s;
  const auto slash = text.find('/');
  auto number = [](std::string_view t, unsigned& out) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    return !t.empty() && r.ec == std::errc{} && r.ptr == t.data() + t.size();
  };
  if (slash == std::string_view::npos || !number(text.substr(0, slash), s.index) || !number(text.substr(slash + 1), s.count) ||
      s.count < 1 || s.count > 1024 || s.index < 1 || s.index > s.count)
    throw std::invalid_argument("--shard '" + std::string(text.substr(0, 40)) + "': expected K/N with 1 <= K <= N <= 1024 (e.g. 1/2)");
  return s;
}

std::uint64_t Shard::hash(std::string_view session) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis
  for (const char c : session) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;  // FNV prime
  }
  return h;
}

std::uint64_t Shard::bucketHash(std::string_view session) {
  std::uint64_t h = hash(session);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

}  // namespace aspace::stream
