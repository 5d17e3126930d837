#pragma once
// NatNetEncoder: NatNetMessages values into NatNet packets, the inverse of NatNetDecoder for the
// same protocol version: decoding a packet and encoding what came out gives back its bytes (tested
// on every packet of the real Motive traffic). The NatNet simulator (`aspace natnet-serve`), the
// client's commands, the tests and the fuzz seeds all write packets with it.
#include <cstdint>
#include <vector>

#include "aspace/acquisition/natnet/NatNetError.h"
#include "aspace/acquisition/natnet/NatNetMessages.h"

namespace aspace::acquisition::natnet {

class NatNetEncoder {
 public:
  /// `version`: the layout to write (as NatNetDecoder: 2.0 to 4.1).
  explicit NatNetEncoder(Version version = Protocol::kClientDefault);
  const Version& version() const { return version_; }

  /// Replaces `out` with the packet (header included). Throws NatNetError when it would exceed
  /// Protocol::kMaxPacketBytes, or when a value cannot be written in this version's layout (a
  /// rigid body's markers after 2.x, say).
  void encode(const Packet& packet, std::vector<std::uint8_t>& out) const;
  /// The same for one frame; reuses `out`'s storage.
  void encodeFrame(const FrameOfData& frame, std::vector<std::uint8_t>& out) const;

  // The client's and server's everyday packets.
  static void connect(const Sender& client, std::vector<std::uint8_t>& out);
  static void request(const std::string& text, std::vector<std::uint8_t>& out);
  static void requestModelDefinitions(std::vector<std::uint8_t>& out);
  static void echoRequest(std::uint64_t client_stamp, std::vector<std::uint8_t>& out);
  static void keepAlive(std::vector<std::uint8_t>& out);
  /// A Response of 4 bytes: a float (FrameRate) or an int32 (AnalogSamplesPerMocapFrame).
  static void responseFloat(float value, std::vector<std::uint8_t>& out);
  static void responseInt(std::int32_t value, std::vector<std::uint8_t>& out);

 private:
  Version version_;
};

}  // namespace aspace::acquisition::natnet
