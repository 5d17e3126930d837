#include "aspace/stream/Endpoint.h"

#include <charconv>
#include <stdexcept>

namespace aspace::stream {

namespace {
bool allDigits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}
}  // namespace

std::string Endpoint::normalise(std::string_view text) {
  if (text.starts_with(":")) text.remove_prefix(1);
  if (allDigits(text)) return "tcp://127.0.0.1:" + std::string(text);
  if (text.starts_with("tcp://") || text.starts_with("ipc://") || text.starts_with("inproc://"))
    return std::string(text);
  throw std::invalid_argument("endpoint '" + std::string(text) +
                              "': expected a port (5555), tcp://HOST:PORT, ipc://PATH or inproc://NAME");
}

std::string Endpoint::withPortOffset(std::string_view endpoint, int offset) {
  const std::string full = normalise(endpoint);
  const auto colon = full.rfind(':');
  const std::string_view port_text = std::string_view(full).substr(colon + 1);
  int port = 0;
  if (!full.starts_with("tcp://") || !allDigits(port_text) ||
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), port).ec != std::errc{} ||
      port == 0 || port + offset <= 0 || port + offset > 65535)
    throw std::invalid_argument("endpoint '" + full + "': cannot derive a neighbouring port; give it explicitly");
  return full.substr(0, colon + 1) + std::to_string(port + offset);
}

}  // namespace aspace::stream
