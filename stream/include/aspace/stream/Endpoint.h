#pragma once
// Endpoint: turns what a user types into a ZeroMQ address. A bare port ("5555" or ":5555") means
// tcp://127.0.0.1:5555, so nothing listens beyond loopback unless an address says so.
#include <string>
#include <string_view>

namespace aspace::stream {

struct Endpoint {
  /// Full ZeroMQ address; throws std::invalid_argument with the text when it cannot be one.
  static std::string normalise(std::string_view text);
  /// The same address with its TCP port moved by `offset` (the state endpoint default: publish
  /// port + 1). Throws std::invalid_argument for non-TCP addresses or wildcard/ephemeral ports.
  static std::string withPortOffset(std::string_view endpoint, int offset);
};

}  // namespace aspace::stream
