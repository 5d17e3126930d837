#pragma once
// The NatNet messages as values: everything a packet says, decoded (NatNetDecoder) or to be
// encoded (NatNetEncoder). Fields keep what the wire holds, bytes a server leaves uninitialised
// included (Motive sends its name buffer unzeroed), so that decoding then encoding a real packet
// gives back its bytes. Layout per version: docs/natnet.md.
#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "aspace/acquisition/natnet/NatNetProtocol.h"

namespace aspace::acquisition::natnet {

struct Vec3 {
  float x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3&, const Vec3&) = default;
};
struct Quat {
  float x = 0, y = 0, z = 0, w = 1;
  friend bool operator==(const Quat&, const Quat&) = default;
};

/// sSender: who speaks (Connect, Discovery, and the first part of ServerInfo).
struct Sender {
  std::array<char, Protocol::kSenderNameBytes> name_field{};  ///< as sent: a C string, then whatever the buffer held
  Version app_version;
  Version natnet_version;
  /// Bytes after the 264 of sSender (a later client's connection options); kept as sent.
  std::vector<std::uint8_t> extra;

  /// The name up to its NUL.
  std::string name() const;
  /// Sets the name (truncated to 255 bytes) and zeroes the rest of the field.
  void setName(const std::string& name);
  friend bool operator==(const Sender&, const Sender&) = default;
};

/// sSender_Server: Sender, then (NatNet 3.0 and later) the server's high-resolution clock
/// frequency, the data port and whether frames go to a multicast group.
struct ServerInfo {
  Sender sender;
  bool has_connection_info = false;  ///< false: a 2.x server sent sSender alone
  std::uint64_t clock_frequency_hz = 0;  ///< ticks per second of the frame timestamps (QueryPerformanceFrequency)
  std::uint16_t data_port = 0;
  std::uint8_t multicast = 0;  ///< 1 = frames go to multicast_group:data_port, 0 = unicast to each client
  std::array<std::uint8_t, 4> multicast_group{};  ///< IPv4, network order
  std::vector<std::uint8_t> extra;  ///< bytes after the known fields, kept as sent
  friend bool operator==(const ServerInfo&, const ServerInfo&) = default;
};

/// A Request (or MessageString): text up to a NUL, then whatever followed it in the payload.
struct TextMessage {
  std::string text;
  bool terminated = true;            ///< a NUL ended the text (false: the payload ended first)
  std::vector<std::uint8_t> tail;    ///< bytes after the NUL
  friend bool operator==(const TextMessage&, const TextMessage&) = default;
};

struct EchoRequest {
  std::uint64_t client_stamp = 0;
  friend bool operator==(const EchoRequest&, const EchoRequest&) = default;
};
struct EchoResponse {
  std::uint64_t client_stamp = 0;  ///< the request's, returned
  std::uint64_t server_stamp = 0;  ///< server's high-resolution clock when it answered
  friend bool operator==(const EchoResponse&, const EchoResponse&) = default;
};

/// A payload kept as bytes: a Response (its meaning depends on the request), empty requests,
/// and message ids this decoder does not know.
struct RawPayload {
  std::vector<std::uint8_t> bytes;
  friend bool operator==(const RawPayload&, const RawPayload&) = default;
};

// ---- Data descriptions (ModelDef) ----

struct MarkerSetDescription {
  std::string name;
  std::vector<std::string> markers;
  friend bool operator==(const MarkerSetDescription&, const MarkerSetDescription&) = default;
};
struct RigidBodyMarkerDescription {  ///< NatNet 3.0 and later
  Vec3 offset;
  std::int32_t active_label = 0;
  std::string name;  ///< NatNet 4.0 and later
  friend bool operator==(const RigidBodyMarkerDescription&, const RigidBodyMarkerDescription&) = default;
};
struct RigidBodyDescription {
  std::string name;  ///< NatNet 2.0 and later
  std::int32_t id = 0;
  std::int32_t parent_id = -1;
  Vec3 offset;
  std::vector<RigidBodyMarkerDescription> markers;  ///< NatNet 3.0 and later
  friend bool operator==(const RigidBodyDescription&, const RigidBodyDescription&) = default;
};
struct SkeletonDescription {
  std::string name;
  std::int32_t id = 0;
  std::vector<RigidBodyDescription> bones;
  friend bool operator==(const SkeletonDescription&, const SkeletonDescription&) = default;
};
struct ForcePlateDescription {
  std::int32_t id = 0;
  std::string serial;
  float width = 0, length = 0;
  Vec3 origin;
  std::array<float, 144> calibration{};  ///< 12 x 12, row-major
  std::array<Vec3, 4> corners{};
  std::int32_t plate_type = 0;
  std::int32_t channel_data_type = 0;
  std::vector<std::string> channels;
  friend bool operator==(const ForcePlateDescription&, const ForcePlateDescription&) = default;
};
struct DeviceDescription {
  std::int32_t id = 0;
  std::string name;
  std::string serial;
  std::int32_t device_type = 0;
  std::int32_t channel_data_type = 0;
  std::vector<std::string> channels;
  friend bool operator==(const DeviceDescription&, const DeviceDescription&) = default;
};
struct CameraDescription {
  std::string name;
  Vec3 position;
  Quat orientation;
  friend bool operator==(const CameraDescription&, const CameraDescription&) = default;
};
/// NatNet 4.1 and later say each dataset's size: a type this decoder does not know is kept as bytes.
struct OtherDescription {
  std::int32_t type = 0;
  std::vector<std::uint8_t> bytes;
  friend bool operator==(const OtherDescription&, const OtherDescription&) = default;
};
using Dataset = std::variant<MarkerSetDescription, RigidBodyDescription, SkeletonDescription, ForcePlateDescription,
                             DeviceDescription, CameraDescription, OtherDescription>;

struct ModelDefinitions {
  std::vector<Dataset> datasets;
  friend bool operator==(const ModelDefinitions&, const ModelDefinitions&) = default;
};

// ---- Frame of data ----

struct MarkerSetData {
  std::string name;
  std::vector<Vec3> markers;
  friend bool operator==(const MarkerSetData&, const MarkerSetData&) = default;
};
struct RigidBodyMarker {  ///< in rigid-body data before NatNet 3.0 only
  Vec3 position;
  std::int32_t id = 0;  ///< 2.0 and later
  float size = 0;       ///< 2.0 and later
  friend bool operator==(const RigidBodyMarker&, const RigidBodyMarker&) = default;
};
struct RigidBodyData {
  std::int32_t id = 0;
  Vec3 position;
  Quat orientation;
  std::vector<RigidBodyMarker> markers;  ///< before 3.0 only
  float mean_error = 0;                  ///< 2.0 and later
  std::int16_t params = 0;               ///< 2.6 and later; bit 0: tracking valid
  bool trackingValid() const { return (params & 0x01) != 0; }
  friend bool operator==(const RigidBodyData&, const RigidBodyData&) = default;
};
struct SkeletonData {
  std::int32_t id = 0;
  std::vector<RigidBodyData> bones;
  friend bool operator==(const SkeletonData&, const SkeletonData&) = default;
};
struct LabelledMarker {
  std::int32_t id = 0;  ///< model id in the high 16 bits, marker id in the low 16
  Vec3 position;
  float size = 0;
  std::int16_t params = 0;  ///< MarkerParams bits; 2.6 and later
  float residual = 0;       ///< metres; 3.0 and later
  std::uint16_t modelId() const { return static_cast<std::uint16_t>(static_cast<std::uint32_t>(id) >> 16); }
  std::uint16_t markerId() const { return static_cast<std::uint16_t>(static_cast<std::uint32_t>(id) & 0xFFFFu); }
  bool occluded() const { return (params & MarkerParams::kOccluded) != 0; }
  friend bool operator==(const LabelledMarker&, const LabelledMarker&) = default;
};
/// Force-plate and device data: per channel, the samples of this mocap frame.
struct AnalogData {
  std::int32_t id = 0;
  std::vector<std::vector<float>> channels;
  friend bool operator==(const AnalogData&, const AnalogData&) = default;
};

struct FrameOfData {
  std::int32_t frame_number = 0;
  std::vector<MarkerSetData> marker_sets;
  std::vector<Vec3> other_markers;  ///< unlabelled markers
  std::vector<RigidBodyData> rigid_bodies;
  std::vector<SkeletonData> skeletons;  ///< 2.1 and later
  /// NatNet 4.1 and later: the asset section (trained markersets), kept as bytes with its count.
  std::int32_t asset_count = 0;
  std::vector<std::uint8_t> assets;
  std::vector<LabelledMarker> labelled_markers;  ///< 2.3 and later
  std::vector<AnalogData> force_plates;          ///< 2.9 and later
  std::vector<AnalogData> devices;               ///< 2.11 and later
  std::uint32_t timecode = 0;
  std::uint32_t timecode_subframe = 0;
  double timestamp = 0;  ///< seconds since the server started (a float before 2.7)
  std::uint64_t mid_exposure_ticks = 0;   ///< 3.0 and later, server's high-resolution clock
  std::uint64_t data_received_ticks = 0;  ///< 3.0 and later: camera data reached the server
  std::uint64_t transmit_ticks = 0;       ///< 3.0 and later: the server sent this packet
  std::uint32_t precision_seconds = 0;    ///< 4.1 and later
  std::uint32_t precision_fraction = 0;   ///< 4.1 and later
  std::int16_t params = 0;                ///< FrameParams bits
  std::int32_t end_tag = 0;               ///< end-of-data tag, 0 as sent
  bool modelListChanged() const { return (params & FrameParams::kModelListChanged) != 0; }
  friend bool operator==(const FrameOfData&, const FrameOfData&) = default;
};

/// Any packet: its id and what it carries. Connect and Discovery carry a Sender, ServerInfo a
/// ServerInfo, Request and MessageString text, ModelDef and FrameOfData their descriptions and
/// frame, echoes their stamps, everything else its bytes.
using Body = std::variant<Sender, ServerInfo, TextMessage, ModelDefinitions, FrameOfData, EchoRequest, EchoResponse, RawPayload>;
struct Packet {
  std::uint16_t id = 0;
  Body body;
  friend bool operator==(const Packet&, const Packet&) = default;
};

}  // namespace aspace::acquisition::natnet
