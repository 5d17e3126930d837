#pragma once
// aspace::base — the range of a TCP/UDP port number as endpoints and addresses are checked against.

namespace aspace::base {

inline constexpr int kMaxPort = 65535;  ///< ports are 16-bit: 1..kMaxPort to connect or bind, 0 for any free one

}  // namespace aspace::base
