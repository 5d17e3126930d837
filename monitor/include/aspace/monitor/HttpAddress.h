#pragma once
// HttpAddress: what a user types for --http, as a host and port to bind. A bare port ("8090" or
// ":8090") means 127.0.0.1, like every endpoint of the house (stream::Endpoint): nothing listens
// beyond loopback unless an address says so. Port 0 asks the system for a free port.
#include <string>
#include <string_view>

namespace aspace::monitor {

struct HttpAddress {
  std::string host = "127.0.0.1";
  int port = 0;

  /// Throws std::invalid_argument quoting the text when it is not PORT, :PORT or HOST:PORT.
  static HttpAddress parse(std::string_view text);
};

}  // namespace aspace::monitor
