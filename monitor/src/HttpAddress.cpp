#include "aspace/monitor/HttpAddress.h"

#include "aspace/base/NetworkPort.h"

#include <charconv>
#include <stdexcept>

namespace aspace::monitor {

HttpAddress HttpAddress::parse(std::string_view text) {
  auto fail = [&](const char* why) {
    return std::invalid_argument("--http '" + std::string(text) + "': " + why + " (expected PORT, :PORT or HOST:PORT)");
  };
  HttpAddress out;
  std::string_view port = text;
  if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    std::string_view host = text.substr(0, colon);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
    if (!host.empty()) out.host = std::string(host);
    port = text.substr(colon + 1);
  }
  if (out.host.find_first_of(" /") != std::string::npos) throw fail("not a host name or address");
  const auto r = std::from_chars(port.data(), port.data() + port.size(), out.port);
  if (port.empty() || r.ec != std::errc{} || r.ptr != port.data() + port.size()) throw fail("the port is not a number");
  if (out.port < 0 || out.port > base::kMaxPort) throw fail("the port is out of range");
  return out;
}

}  // namespace aspace::monitor
