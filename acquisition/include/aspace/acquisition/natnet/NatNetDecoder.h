#pragma once
// NatNetDecoder: NatNet packets (one UDP datagram each) into NatNetMessages values, for the
// layout of one protocol version (the server's, from its ServerInfo). Written from the documented
// layout (docs/natnet.md); NatNet 3.0 is checked on real Motive 2.1 traffic, 2.x and 4.x on
// synthetic packets only. Every read is bounded by the datagram: counts are checked against the
// bytes left before anything is sized by them, so a packet costs at most memory proportional to
// its own length. A packet that breaks the layout throws NatNetError naming the message, the byte,
// what was expected and what was found; nothing else is thrown.
#include <cstdint>
#include <span>

#include "aspace/acquisition/natnet/NatNetError.h"
#include "aspace/acquisition/natnet/NatNetMessages.h"

namespace aspace::acquisition::natnet {

class NatNetDecoder {
 public:
  /// `version`: the server's NatNet version (ServerInfo.sender.natnet_version). Versions before
  /// 2.0 are refused (std::invalid_argument); those after 4.1 are read as 4.1.
  explicit NatNetDecoder(Version version = Protocol::kClientDefault);
  void setVersion(Version version);
  const Version& version() const { return version_; }

  /// The message id of a datagram, after checking that it holds the 4-byte header and exactly
  /// the payload the header announces.
  static std::uint16_t messageId(std::span<const std::uint8_t> datagram);

  /// Any packet.
  Packet decode(std::span<const std::uint8_t> datagram) const;
  /// A FrameOfData into `out`, reusing its storage: once warmed up by frames as large, decoding
  /// allocates nothing.
  void decodeFrame(std::span<const std::uint8_t> datagram, FrameOfData& out) const;
  ServerInfo decodeServerInfo(std::span<const std::uint8_t> datagram) const;
  ModelDefinitions decodeModelDefinitions(std::span<const std::uint8_t> datagram) const;

 private:
  Version version_;
};

}  // namespace aspace::acquisition::natnet
