#pragma once
// aspace::acquisition::natnet — OptiTrack Motive's NatNet streaming protocol, written from its
// documented packet layout (docs/natnet.md): message ids, the protocol version a layout depends on,
// ports and limits. Values only; the layouts are in NatNetDecoder / NatNetEncoder.
// May use: std only. No sockets here (UdpSocket), no wire messages (NatNetMarkerLayout).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace aspace::acquisition::natnet {

/// Message ids of the 4-byte packet header (uint16 id, uint16 payload bytes, little-endian).
enum class MessageId : std::uint16_t {
  Connect = 0,              ///< client -> server: sSender (name, app and NatNet version)
  ServerInfo = 1,           ///< server -> client: sSender + clock frequency, data port, multicast group
  Request = 2,              ///< client -> server: a NUL-terminated command ("FrameRate", ...)
  Response = 3,             ///< server -> client: the answer to a Request (its bytes depend on the request)
  RequestModelDef = 4,      ///< client -> server: send the data descriptions
  ModelDef = 5,             ///< server -> client: data descriptions (marker sets, rigid bodies, skeletons, ...)
  RequestFrameOfData = 6,
  FrameOfData = 7,          ///< server -> clients: one frame of mocap data
  MessageString = 8,
  Disconnect = 9,
  KeepAlive = 10,
  DisconnectByTimeout = 11,
  EchoRequest = 12,         ///< client -> server: uint64 client timestamp
  EchoResponse = 13,        ///< server -> client: that timestamp + uint64 server timestamp
  Discovery = 14,           ///< client -> broadcast: sSender, answered by ServerInfo
  UnrecognizedRequest = 100,
};

/// A name for messages and logs ("FrameOfData", or "message 77" when unknown).
std::string messageName(std::uint16_t id);

/// A four-part version as NatNet sends it (major, minor, build, revision).
struct Version {
  std::array<std::uint8_t, 4> parts{};

  constexpr Version() = default;
  constexpr Version(int major, int minor, int build = 0, int revision = 0)
      : parts{static_cast<std::uint8_t>(major), static_cast<std::uint8_t>(minor), static_cast<std::uint8_t>(build),
              static_cast<std::uint8_t>(revision)} {}
  constexpr int major() const { return parts[0]; }
  constexpr int minor() const { return parts[1]; }
  /// This version is `major.minor` or later.
  constexpr bool atLeast(int major, int minor) const {
    return parts[0] > major || (parts[0] == major && parts[1] >= minor);
  }
  /// "3.0.0.0"
  std::string str() const;
  /// "3", "3.0", "4.1.0.0"; throws std::invalid_argument naming the text otherwise.
  static Version parse(std::string_view text);
  friend constexpr bool operator==(const Version&, const Version&) = default;
};

/// Protocol constants.
struct Protocol {
  static constexpr std::uint16_t kCommandPort = 1510;  ///< Motive's default command port
  static constexpr std::uint16_t kDataPort = 1511;     ///< Motive's default data port
  static constexpr const char* kMulticastGroup = "239.255.42.99";  ///< Motive's default group
  static constexpr std::size_t kHeaderBytes = 4;
  /// The largest UDP payload over IPv4; no NatNet packet can be longer, and the header's uint16
  /// length cannot say more than 65535 anyway. Every receive buffer is this size, once.
  static constexpr std::size_t kMaxPacketBytes = 65507;
  static constexpr std::size_t kSenderNameBytes = 256;  ///< sSender.szName
  /// The oldest layout decoded (2.0: rigid-body mean error, names in descriptions). 1.x is refused.
  static constexpr Version kOldest{2, 0};
  /// The newest layout written from documentation; later versions are decoded as this one.
  static constexpr Version kNewest{4, 1};
  /// What aspace asks for and announces when connecting: the layout checked on real packets.
  static constexpr Version kClientDefault{3, 0};
};

/// Bits of FrameOfData.params (per frame).
struct FrameParams {
  static constexpr std::int16_t kRecording = 0x01;
  static constexpr std::int16_t kModelListChanged = 0x02;  ///< tracked models changed: re-read descriptions
};

/// Bits of a labelled marker's params.
struct MarkerParams {
  static constexpr std::int16_t kOccluded = 0x01;          ///< not seen this frame (position is a guess)
  static constexpr std::int16_t kPointCloudSolved = 0x02;  ///< position from the point cloud
  static constexpr std::int16_t kModelSolved = 0x04;       ///< position filled in from the model
  static constexpr std::int16_t kHasModel = 0x08;          ///< belongs to a rigid body / skeleton
  static constexpr std::int16_t kUnlabelled = 0x10;
  static constexpr std::int16_t kActive = 0x20;            ///< an active (LED) marker
};

/// Dataset types of a ModelDef.
enum class DatasetType : std::int32_t {
  MarkerSet = 0,
  RigidBody = 1,
  Skeleton = 2,
  ForcePlate = 3,
  Device = 4,
  Camera = 5,
};

}  // namespace aspace::acquisition::natnet
