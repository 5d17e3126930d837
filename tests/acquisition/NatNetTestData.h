#pragma once
// The real NatNet 3.0 traffic of data/natnet/ (Motive 2.1, provenance in data/SOURCES.md) for the
// NatNet tests: the pcapng's datagrams, the single packets, and OptiTrack SampleClient's print-out.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "PcapngReader.h"

namespace aspace::test {

inline const std::string kNatNetDir = std::string(ASPACE_DATA_DIR) + "/natnet/";

inline const std::vector<UdpDatagram>& natnetTraffic() {
  static const std::vector<UdpDatagram> packets = readPcapngUdp(kNatNetDir + "traffic.pcapng");
  return packets;
}

inline std::vector<std::uint8_t> natnetPacket(const std::string& name) {
  std::ifstream in(kNatNetDir + name, std::ios::binary);
  if (!in) throw std::runtime_error(kNatNetDir + name + ": cannot open");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// printf("%.Nf") of a value, N = the decimals of `printed`: what a value prints as at the
/// precision it was printed with.
inline std::string asPrinted(double value, const std::string& printed) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

}  // namespace aspace::test
