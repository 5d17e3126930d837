#pragma once
// A small pcapng reader for the tests: the UDP datagrams of a capture (Ethernet + IPv4, as
// Wireshark/dumpcap write them), with their addresses, ports and capture time. Section header,
// interface description (timestamp resolution) and enhanced/simple packet blocks are read; other
// blocks are skipped by their length. Throws std::runtime_error naming the file and the block on
// anything it cannot read. Written from the pcapng block layout (IETF draft-ietf-opsawg-pcapng).
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace aspace::test {

struct UdpDatagram {
  std::uint64_t time_ns = 0;  ///< capture time since 1970 (interface resolution converted)
  std::string source, destination;  ///< dotted IPv4
  std::uint16_t source_port = 0, destination_port = 0;
  std::vector<std::uint8_t> payload;
};

inline std::vector<UdpDatagram> readPcapngUdp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::vector<std::uint8_t> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto fail = [&](std::size_t at, const std::string& why) {
    throw std::runtime_error(path + ": block at byte " + std::to_string(at) + ": " + why);
  };
  auto le32 = [&](std::size_t at) {
    return std::uint32_t(d[at]) | std::uint32_t(d[at + 1]) << 8 | std::uint32_t(d[at + 2]) << 16 |
           std::uint32_t(d[at + 3]) << 24;
  };
  auto le16 = [&](std::size_t at) { return std::uint16_t(d[at] | d[at + 1] << 8); };
  auto be16 = [&](const std::vector<std::uint8_t>& p, std::size_t at) { return std::uint16_t(p[at] << 8 | p[at + 1]); };
  auto ip = [](const std::uint8_t* b) {
    return std::to_string(b[0]) + "." + std::to_string(b[1]) + "." + std::to_string(b[2]) + "." + std::to_string(b[3]);
  };

  std::vector<UdpDatagram> out;
  std::vector<std::uint64_t> ticks_per_second;  // per interface
  std::vector<std::uint16_t> link_types;
  std::size_t at = 0;
  while (at < d.size()) {
    if (d.size() - at < 12) fail(at, "truncated block header");
    const std::uint32_t type = le32(at), length = le32(at + 4);
    if (length < 12 || length % 4 != 0 || length > d.size() - at) fail(at, "bad block length " + std::to_string(length));
    if (le32(at + length - 4) != length) fail(at, "trailing block length differs");
    const std::size_t body = at + 8, body_end = at + length - 4;
    if (type == 0x0A0D0D0A) {  // section header
      if (le32(body) != 0x1A2B3C4D) fail(at, "not little-endian (byte-order magic)");
      ticks_per_second.clear();
      link_types.clear();
    } else if (type == 1) {  // interface description
      link_types.push_back(le16(body));
      std::uint64_t tps = 1000000;  // default resolution: microseconds
      for (std::size_t o = body + 8; o + 4 <= body_end;) {
        const std::uint16_t code = le16(o), len = le16(o + 2);
        if (code == 0) break;
        if (code == 9 && len == 1) {  // if_tsresol
          const std::uint8_t r = d[o + 4];
          tps = 1;
          for (int k = 0; k < (r & 0x7F); ++k) tps *= (r & 0x80) ? 2 : 10;
        }
        o += 4 + ((len + 3u) & ~3u);
      }
      ticks_per_second.push_back(tps);
    } else if (type == 6 || type == 3) {  // enhanced / simple packet
      std::uint32_t iface = 0, captured = 0;
      std::uint64_t ts = 0;
      std::size_t data = 0;
      if (type == 6) {
        iface = le32(body);
        ts = (std::uint64_t(le32(body + 4)) << 32) | le32(body + 8);
        captured = le32(body + 12);
        data = body + 20;
      } else {
        captured = std::min<std::uint32_t>(le32(body), static_cast<std::uint32_t>(body_end - body - 4));
        data = body + 4;
      }
      if (iface >= link_types.size()) fail(at, "packet on undeclared interface " + std::to_string(iface));
      if (data + captured > body_end) fail(at, "captured length beyond the block");
      if (link_types[iface] != 1) fail(at, "link type " + std::to_string(link_types[iface]) + ", expected Ethernet (1)");
      const std::vector<std::uint8_t> frame(d.begin() + data, d.begin() + data + captured);
      if (frame.size() < 14 + 20 || be16(frame, 12) != 0x0800) continue;  // not IPv4
      const std::size_t ihl = (frame[14] & 0x0F) * 4u;
      if ((be16(frame, 20) & 0x3FFF) != 0) fail(at, "fragmented IPv4 packet (not reassembled here)");
      if (frame[23] != 17) continue;  // not UDP
      const std::size_t udp = 14 + ihl;
      if (frame.size() < udp + 8) fail(at, "truncated UDP header");
      const std::uint16_t udp_len = be16(frame, udp + 4);
      if (udp_len < 8 || udp + udp_len > frame.size()) fail(at, "UDP length beyond the captured bytes (snap length?)");
      UdpDatagram g;
      const std::uint64_t tps = ticks_per_second[iface];
      g.time_ns = tps == 1000000000 ? ts : (ts / tps) * 1000000000ull + (ts % tps) * 1000000000ull / tps;
      g.source = ip(&frame[26]);
      g.destination = ip(&frame[30]);
      g.source_port = be16(frame, udp);
      g.destination_port = be16(frame, udp + 2);
      g.payload.assign(frame.begin() + udp + 8, frame.begin() + udp + udp_len);
      out.push_back(std::move(g));
    }
    at += length;
  }
  return out;
}

}  // namespace aspace::test
