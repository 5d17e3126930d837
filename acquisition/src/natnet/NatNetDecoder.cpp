#include "aspace/acquisition/natnet/NatNetDecoder.h"

#include <stdexcept>

#include "NatNetBytes.h"

namespace aspace::acquisition::natnet {
namespace {

using detail::PacketReader;

std::span<const std::uint8_t> payloadOf(std::span<const std::uint8_t> datagram) {
  return datagram.subspan(Protocol::kHeaderBytes);
}

// ---- sections shared by several messages ----

void readSender(PacketReader& r, Sender& s) {
  r.raw(s.name_field.data(), s.name_field.size(), "sender name");
  r.raw(s.app_version.parts.data(), 4, "application version");
  r.raw(s.natnet_version.parts.data(), 4, "NatNet version");
}

// NatNet 4.1 and later put the byte size of a section after its count (frame sections) or its
// type (descriptions). Reads it and narrows the reader to it; returns what leave() needs.
struct Section {
  bool sized = false;
  std::size_t outer = 0;
};
Section enterSection(PacketReader& r, const char* what) {
  Section s;
  if (!r.version().atLeast(4, 1)) return s;
  const std::int32_t bytes = r.i32(what);
  if (bytes < 0) r.fail(std::string(what) + ": expected a size >= 0, found " + std::to_string(bytes));
  s.sized = true;
  s.outer = r.enter(static_cast<std::size_t>(bytes), what);
  return s;
}
void leaveSection(PacketReader& r, const Section& s, const char* what) {
  if (s.sized) r.leave(s.outer, what);
}

// ---- descriptions ----

void readRigidBodyDescription(PacketReader& r, RigidBodyDescription& d) {
  const Version& v = r.version();
  if (v.atLeast(2, 0)) r.string(d.name, "rigid body name");
  d.id = r.i32("rigid body id");
  d.parent_id = r.i32("rigid body parent id");
  d.offset = r.vec3("rigid body offset");
  d.markers.clear();
  if (!v.atLeast(3, 0)) return;
  // Three blocks: every marker's offset, then every marker's active label, then (4.0) every name.
  const std::size_t n = r.count("rigid body marker count", 16 + (v.atLeast(4, 0) ? 1 : 0));
  d.markers.resize(n);
  for (auto& m : d.markers) m.offset = r.vec3("rigid body marker offset");
  for (auto& m : d.markers) m.active_label = r.i32("rigid body marker active label");
  if (v.atLeast(4, 0))
    for (auto& m : d.markers) r.string(m.name, "rigid body marker name");
}

// Force plate and device descriptions end alike: the channels' data type, then their names.
template <class Description>
void readChannels(PacketReader& r, Description& d, const char* data_type, const char* count, const char* name) {
  d.channel_data_type = r.i32(data_type);
  d.channels.resize(r.count(count, 1));
  for (auto& c : d.channels) r.string(c, name);
}

Dataset readDataset(PacketReader& r, std::int32_t type, bool sized) {
  switch (static_cast<DatasetType>(type)) {
    case DatasetType::MarkerSet: {
      MarkerSetDescription d;
      r.string(d.name, "marker set name");
      d.markers.resize(r.count("marker set marker count", 1));
      for (auto& name : d.markers) r.string(name, "marker set marker name");
      return d;
    }
    case DatasetType::RigidBody: {
      RigidBodyDescription d;
      readRigidBodyDescription(r, d);
      return d;
    }
    case DatasetType::Skeleton: {
      SkeletonDescription d;
      r.string(d.name, "skeleton name");
      d.id = r.i32("skeleton id");
      d.bones.resize(r.count("skeleton bone count", 20));
      for (auto& b : d.bones) readRigidBodyDescription(r, b);
      return d;
    }
    case DatasetType::ForcePlate: {
      ForcePlateDescription d;
      d.id = r.i32("force plate id");
      r.string(d.serial, "force plate serial");
      d.width = r.f32("force plate width");
      d.length = r.f32("force plate length");
      d.origin = r.vec3("force plate origin");
      for (float& c : d.calibration) c = r.f32("force plate calibration matrix");
      for (Vec3& c : d.corners) c = r.vec3("force plate corners");
      d.plate_type = r.i32("force plate type");
      readChannels(r, d, "force plate channel data type", "force plate channel count", "force plate channel name");
      return d;
    }
    case DatasetType::Device: {
      DeviceDescription d;
      d.id = r.i32("device id");
      r.string(d.name, "device name");
      r.string(d.serial, "device serial");
      d.device_type = r.i32("device type");
      readChannels(r, d, "device channel data type", "device channel count", "device channel name");
      return d;
    }
    case DatasetType::Camera: {
      CameraDescription d;
      r.string(d.name, "camera name");
      d.position = r.vec3("camera position");
      d.orientation = r.quat("camera orientation");
      return d;
    }
  }
  if (!sized)
    r.fail("dataset type " + std::to_string(type) +
           ": expected 0-5 (marker set, rigid body, skeleton, force plate, device, camera); before NatNet 4.1 an "
           "unknown type cannot be skipped");
  OtherDescription d;
  d.type = type;
  r.rest(d.bytes);
  return d;
}

// ---- frame sections ----

void readRigidBody(PacketReader& r, RigidBodyData& b) {
  const Version& v = r.version();
  b.id = r.i32("rigid body id");
  b.position = r.vec3("rigid body position");
  b.orientation = r.quat("rigid body orientation");
  if (!v.atLeast(3, 0)) {
    const std::size_t n = r.count("rigid body marker count", v.atLeast(2, 0) ? 20 : 12);
    b.markers.resize(n);
    for (auto& m : b.markers) m.position = r.vec3("rigid body marker position");
    if (v.atLeast(2, 0)) {
      for (auto& m : b.markers) m.id = r.i32("rigid body marker id");
      for (auto& m : b.markers) m.size = r.f32("rigid body marker size");
    }
  } else {
    b.markers.clear();
  }
  b.mean_error = v.atLeast(2, 0) ? r.f32("rigid body mean error") : 0.0f;
  b.params = v.atLeast(2, 6) ? r.i16("rigid body params") : std::int16_t(0);
}

std::size_t rigidBodyMinBytes(const Version& v) {
  return 32 + (v.atLeast(3, 0) ? 0 : 4) + (v.atLeast(2, 0) ? 4 : 0) + (v.atLeast(2, 6) ? 2 : 0);
}

// Force plates and devices: count, (4.1: section size), then per item its id and channels of samples.
struct AnalogNames {
  const char *count, *size, *id, *channels, *samples, *sample, *section;
};
constexpr AnalogNames kForcePlateNames{"force plate count", "force plate section size", "force plate id",
                                       "force plate channel count", "force plate sample count", "force plate sample",
                                       "force plates"};
constexpr AnalogNames kDeviceNames{"device count", "device section size", "device id", "device channel count",
                                   "device sample count", "device sample", "devices"};

void readAnalog(PacketReader& r, std::vector<AnalogData>& out, const AnalogNames& n) {
  out.resize(r.count(n.count, 8));
  const Section s = enterSection(r, n.size);
  for (auto& a : out) {
    a.id = r.i32(n.id);
    a.channels.resize(r.count(n.channels, 4));
    for (auto& c : a.channels) {
      c.resize(r.count(n.samples, 4));
      for (float& x : c) x = r.f32(n.sample);
    }
  }
  leaveSection(r, s, n.section);
}

// Count, (4.1: section size), items: the marker sets, the other markers and the rigid bodies.
void readMarkers(PacketReader& r, FrameOfData& f) {
  f.marker_sets.resize(r.count("marker set count", 5));
  Section s = enterSection(r, "marker set section size");
  for (auto& set : f.marker_sets) {
    r.string(set.name, "marker set name");
    set.markers.resize(r.count("marker set marker count", 12));
    for (auto& m : set.markers) m = r.vec3("marker set marker position");
  }
  leaveSection(r, s, "marker sets");

  f.other_markers.resize(r.count("other marker count", 12));
  s = enterSection(r, "other marker section size");
  for (auto& m : f.other_markers) m = r.vec3("other marker position");
  leaveSection(r, s, "other markers");

  f.rigid_bodies.resize(r.count("rigid body count", rigidBodyMinBytes(r.version())));
  s = enterSection(r, "rigid body section size");
  for (auto& b : f.rigid_bodies) readRigidBody(r, b);
  leaveSection(r, s, "rigid bodies");
}

void readSkeletons(PacketReader& r, FrameOfData& f) {
  f.skeletons.clear();
  if (!r.version().atLeast(2, 1)) return;
  f.skeletons.resize(r.count("skeleton count", 8));
  const Section s = enterSection(r, "skeleton section size");
  for (auto& sk : f.skeletons) {
    sk.id = r.i32("skeleton id");
    sk.bones.resize(r.count("skeleton bone count", rigidBodyMinBytes(r.version())));
    for (auto& b : sk.bones) readRigidBody(r, b);
  }
  leaveSection(r, s, "skeletons");
}

// NatNet 4.1 assets: kept as bytes (count and section size checked).
void readAssets(PacketReader& r, FrameOfData& f) {
  f.asset_count = 0;
  f.assets.clear();
  if (!r.version().atLeast(4, 1)) return;
  const std::int32_t n = r.i32("asset count");
  if (n < 0) r.fail("asset count: expected a count >= 0, found " + std::to_string(n));
  f.asset_count = n;
  const std::int32_t bytes = r.i32("asset section size");
  if (bytes < 0) r.fail("asset section size: expected a size >= 0, found " + std::to_string(bytes));
  r.bytes(static_cast<std::size_t>(bytes), f.assets, "asset section");
}

void readLabelledMarkers(PacketReader& r, FrameOfData& f) {
  const Version& v = r.version();
  f.labelled_markers.clear();
  if (!v.atLeast(2, 3)) return;
  const std::size_t each = 20 + (v.atLeast(2, 6) ? 2 : 0) + (v.atLeast(3, 0) ? 4 : 0);
  f.labelled_markers.resize(r.count("labelled marker count", each));
  const Section s = enterSection(r, "labelled marker section size");
  for (auto& m : f.labelled_markers) {
    m.id = r.i32("labelled marker id");
    m.position = r.vec3("labelled marker position");
    m.size = r.f32("labelled marker size");
    m.params = v.atLeast(2, 6) ? r.i16("labelled marker params") : std::int16_t(0);
    m.residual = v.atLeast(3, 0) ? r.f32("labelled marker residual") : 0.0f;
  }
  leaveSection(r, s, "labelled markers");
}

// Timecode, timestamp, (3.0) camera ticks and (4.1) the precision timestamp.
void readTimes(PacketReader& r, FrameOfData& f) {
  const Version& v = r.version();
  f.timecode = r.u32("timecode");
  f.timecode_subframe = r.u32("timecode subframe");
  f.timestamp = v.atLeast(2, 7) ? r.f64("timestamp") : static_cast<double>(r.f32("timestamp"));
  if (v.atLeast(3, 0)) {
    f.mid_exposure_ticks = r.u64("camera mid-exposure timestamp");
    f.data_received_ticks = r.u64("camera data received timestamp");
    f.transmit_ticks = r.u64("transmit timestamp");
  } else {
    f.mid_exposure_ticks = f.data_received_ticks = f.transmit_ticks = 0;
  }
  if (v.atLeast(4, 1)) {
    f.precision_seconds = r.u32("precision timestamp seconds");
    f.precision_fraction = r.u32("precision timestamp fraction");
  } else {
    f.precision_seconds = f.precision_fraction = 0;
  }
}

void readFrame(PacketReader& r, FrameOfData& f) {
  const Version& v = r.version();
  f.frame_number = r.i32("frame number");
  readMarkers(r, f);
  readSkeletons(r, f);
  readAssets(r, f);
  readLabelledMarkers(r, f);
  f.force_plates.clear();
  if (v.atLeast(2, 9)) readAnalog(r, f.force_plates, kForcePlateNames);
  f.devices.clear();
  if (v.atLeast(2, 11)) readAnalog(r, f.devices, kDeviceNames);
  readTimes(r, f);
  f.params = r.i16("frame params");
  f.end_tag = r.i32("end-of-data tag");
  if (r.remaining() != 0)
    r.fail("expected the packet to end after the end-of-data tag, found " + std::to_string(r.remaining()) + " more bytes");
}

void readTextMessage(PacketReader& r, TextMessage& t) {
  std::vector<std::uint8_t> all;
  r.rest(all);
  std::size_t n = 0;
  while (n < all.size() && all[n] != 0) ++n;
  t.text.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n));
  t.terminated = n < all.size();
  t.tail.assign(all.begin() + static_cast<std::ptrdiff_t>(t.terminated ? n + 1 : n), all.end());
}

}  // namespace

NatNetDecoder::NatNetDecoder(Version version) { setVersion(version); }

void NatNetDecoder::setVersion(Version version) {
  if (!version.atLeast(Protocol::kOldest.major(), Protocol::kOldest.minor()))
    throw std::invalid_argument("NatNet " + version.str() + " is not supported: expected 2.0 or later");
  version_ = version.atLeast(Protocol::kNewest.major(), Protocol::kNewest.minor()) ? Protocol::kNewest : version;
}

std::uint16_t NatNetDecoder::messageId(std::span<const std::uint8_t> datagram) {
  if (datagram.size() < Protocol::kHeaderBytes)
    throw NatNetError("packet of " + std::to_string(datagram.size()) + " bytes: expected at least the 4-byte header");
  const std::uint16_t id = static_cast<std::uint16_t>(datagram[0] | (datagram[1] << 8));
  const std::size_t declared = static_cast<std::size_t>(datagram[2] | (datagram[3] << 8));
  if (declared != datagram.size() - Protocol::kHeaderBytes)
    throw NatNetError(messageName(id) + ": header says " + std::to_string(declared) + " payload bytes, the packet holds " +
                      std::to_string(datagram.size() - Protocol::kHeaderBytes));
  return id;
}

void NatNetDecoder::decodeFrame(std::span<const std::uint8_t> datagram, FrameOfData& out) const {
  const std::uint16_t id = messageId(datagram);
  if (id != static_cast<std::uint16_t>(MessageId::FrameOfData))
    throw NatNetError(messageName(id) + ": expected a FrameOfData");
  PacketReader r(payloadOf(datagram), id, version_);
  readFrame(r, out);
}

ServerInfo NatNetDecoder::decodeServerInfo(std::span<const std::uint8_t> datagram) const {
  const std::uint16_t id = messageId(datagram);
  if (id != static_cast<std::uint16_t>(MessageId::ServerInfo)) throw NatNetError(messageName(id) + ": expected a ServerInfo");
  PacketReader r(payloadOf(datagram), id, version_);
  ServerInfo s;
  readSender(r, s.sender);
  if (r.remaining() >= 15) {
    s.has_connection_info = true;
    s.clock_frequency_hz = r.u64("high-resolution clock frequency");
    s.data_port = r.u16("data port");
    s.multicast = r.u8("multicast flag");
    r.raw(s.multicast_group.data(), 4, "multicast group");
  }
  r.rest(s.extra);
  return s;
}

ModelDefinitions NatNetDecoder::decodeModelDefinitions(std::span<const std::uint8_t> datagram) const {
  const std::uint16_t id = messageId(datagram);
  if (id != static_cast<std::uint16_t>(MessageId::ModelDef)) throw NatNetError(messageName(id) + ": expected a ModelDef");
  PacketReader r(payloadOf(datagram), id, version_);
  ModelDefinitions m;
  const std::size_t n = r.count("dataset count", 5);
  m.datasets.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t type = r.i32("dataset type");
    const Section s = enterSection(r, "dataset size");
    m.datasets.push_back(readDataset(r, type, s.sized));
    leaveSection(r, s, "dataset");
  }
  if (r.remaining() != 0)
    r.fail("expected the packet to end after " + std::to_string(n) + " datasets, found " + std::to_string(r.remaining()) +
           " more bytes");
  return m;
}

Packet NatNetDecoder::decode(std::span<const std::uint8_t> datagram) const {
  Packet p;
  p.id = messageId(datagram);
  PacketReader r(payloadOf(datagram), p.id, version_);
  switch (static_cast<MessageId>(p.id)) {
    case MessageId::Connect:
    case MessageId::Discovery: {
      Sender s;
      readSender(r, s);
      r.rest(s.extra);
      p.body = std::move(s);
      return p;
    }
    case MessageId::ServerInfo: p.body = decodeServerInfo(datagram); return p;
    case MessageId::Request:
    case MessageId::MessageString: {
      TextMessage t;
      readTextMessage(r, t);
      p.body = std::move(t);
      return p;
    }
    case MessageId::ModelDef: p.body = decodeModelDefinitions(datagram); return p;
    case MessageId::FrameOfData: {
      FrameOfData f;
      readFrame(r, f);
      p.body = std::move(f);
      return p;
    }
    case MessageId::EchoRequest: {
      if (r.remaining() != 8) r.fail("expected an 8-byte client timestamp, found " + std::to_string(r.remaining()) + " bytes");
      p.body = EchoRequest{r.u64("client timestamp")};
      return p;
    }
    case MessageId::EchoResponse: {
      if (r.remaining() != 16)
        r.fail("expected two 8-byte timestamps, found " + std::to_string(r.remaining()) + " bytes");
      EchoResponse e;
      e.client_stamp = r.u64("client timestamp");
      e.server_stamp = r.u64("server timestamp");
      p.body = e;
      return p;
    }
    default: break;
  }
  RawPayload raw;
  r.rest(raw.bytes);
  p.body = std::move(raw);
  return p;
}

}  // namespace aspace::acquisition::natnet
