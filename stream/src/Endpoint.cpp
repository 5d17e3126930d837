#include "aspace/stream/Endpoint.h"

#include "aspace/base/NetworkPort.h"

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

// A port number as typed: digits only, at most 65535 (ZeroMQ would take 99999 modulo 65536).
long portOf(std::string_view digits) {
  if (digits.size() > 5) return -1;
  long port = 0;
  for (char c : digits) port = port * 10 + (c - '0');
  return port <= base::kMaxPort ? port : -1;
}
}  // namespace

std::string Endpoint::normalise(std::string_view text) {
  const std::string_view typed = text;
  if (text.starts_with(":")) text.remove_prefix(1);
  if (allDigits(text)) {
    const long port = portOf(text);
    if (port < 1)
      throw std::invalid_argument("endpoint '" + std::string(typed) + "': port " + std::string(text.substr(0, 12)) +
                                  " is outside 1-65535");
    return "tcp://127.0.0.1:" + std::to_string(port);
  }
  if (text.starts_with("tcp://")) {
    const auto colon = text.rfind(':');
    const std::string_view port = colon > 5 ? text.substr(colon + 1) : std::string_view();
    // 0 (or *) asks for any free port when binding; anything else must be a real port.
    if (allDigits(port) && portOf(port) < 0)
      throw std::invalid_argument("endpoint '" + std::string(typed) + "': port " + std::string(port.substr(0, 12)) +
                                  " is outside 1-65535");
    return std::string(text);
  }
  if (text.starts_with("ipc://") || text.starts_with("inproc://")) return std::string(text);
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
      port == 0 || port + offset <= 0 || port + offset > base::kMaxPort)
    throw std::invalid_argument("endpoint '" + full + "': cannot derive a neighbouring port; give it explicitly");
  return full.substr(0, colon + 1) + std::to_string(port + offset);
}

}  // namespace aspace::stream
