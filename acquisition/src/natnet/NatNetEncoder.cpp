#include "aspace/acquisition/natnet/NatNetEncoder.h"

#include <stdexcept>

#include "NatNetBytes.h"

namespace aspace::acquisition::natnet {
namespace {

using detail::PacketWriter;

// Writes the header with a placeholder length; finish() fills it in and checks the size.
std::size_t begin(PacketWriter& w, std::uint16_t id) {
  w.u16(id);
  w.u16(0);
  return 2;
}
void finish(PacketWriter& w, std::size_t length_at, std::uint16_t id) {
  const std::size_t payload = w.size() - Protocol::kHeaderBytes;
  if (w.size() > Protocol::kMaxPacketBytes)
    throw NatNetError(messageName(id) + ": " + std::to_string(w.size()) + " bytes, more than the " +
                      std::to_string(Protocol::kMaxPacketBytes) + " a UDP datagram can carry");
  w.patchU16(length_at, static_cast<std::uint16_t>(payload));
}

void writeSender(PacketWriter& w, const Sender& s) {
  w.bytes(s.name_field.data(), s.name_field.size());
  w.bytes(s.app_version.parts.data(), 4);
  w.bytes(s.natnet_version.parts.data(), 4);
}

struct Section {
  bool sized = false;
  std::size_t at = 0;
};
Section beginSection(PacketWriter& w, const Version& v) {
  if (!v.atLeast(4, 1)) return {};
  return {true, w.sizePlaceholder()};
}
void endSection(PacketWriter& w, const Section& s) {
  if (s.sized) w.patchSize(s.at);
}

void writeRigidBodyDescription(PacketWriter& w, const Version& v, const RigidBodyDescription& d) {
  if (v.atLeast(2, 0)) w.string(d.name);
  w.i32(d.id);
  w.i32(d.parent_id);
  w.vec3(d.offset);
  if (!v.atLeast(3, 0)) {
    if (!d.markers.empty())
      throw NatNetError("ModelDef (NatNet " + v.str() + "): rigid body '" + d.name +
                        "' has markers, which descriptions carry from NatNet 3.0 on");
    return;
  }
  w.count(d.markers.size());
  for (const auto& m : d.markers) w.vec3(m.offset);
  for (const auto& m : d.markers) w.i32(m.active_label);
  if (v.atLeast(4, 0))
    for (const auto& m : d.markers) w.string(m.name);
}

void writeDataset(PacketWriter& w, const Version& v, const Dataset& dataset) {
  struct Visitor {
    PacketWriter& w;
    const Version& v;
    void operator()(const MarkerSetDescription& d) const {
      w.string(d.name);
      w.count(d.markers.size());
      for (const auto& m : d.markers) w.string(m);
    }
    void operator()(const RigidBodyDescription& d) const { writeRigidBodyDescription(w, v, d); }
    void operator()(const SkeletonDescription& d) const {
      w.string(d.name);
      w.i32(d.id);
      w.count(d.bones.size());
      for (const auto& b : d.bones) writeRigidBodyDescription(w, v, b);
    }
    void operator()(const ForcePlateDescription& d) const {
      w.i32(d.id);
      w.string(d.serial);
      w.f32(d.width);
      w.f32(d.length);
      w.vec3(d.origin);
      for (float c : d.calibration) w.f32(c);
      for (const Vec3& c : d.corners) w.vec3(c);
      w.i32(d.plate_type);
      w.i32(d.channel_data_type);
      w.count(d.channels.size());
      for (const auto& c : d.channels) w.string(c);
    }
    void operator()(const DeviceDescription& d) const {
      w.i32(d.id);
      w.string(d.name);
      w.string(d.serial);
      w.i32(d.device_type);
      w.i32(d.channel_data_type);
      w.count(d.channels.size());
      for (const auto& c : d.channels) w.string(c);
    }
    void operator()(const CameraDescription& d) const {
      w.string(d.name);
      w.vec3(d.position);
      w.quat(d.orientation);
    }
    void operator()(const OtherDescription& d) const { w.bytes(d.bytes); }
  };
  const std::int32_t type = std::visit(
      [](const auto& d) -> std::int32_t {
        using T = std::decay_t<decltype(d)>;
        if constexpr (std::is_same_v<T, MarkerSetDescription>) return 0;
        else if constexpr (std::is_same_v<T, RigidBodyDescription>) return 1;
        else if constexpr (std::is_same_v<T, SkeletonDescription>) return 2;
        else if constexpr (std::is_same_v<T, ForcePlateDescription>) return 3;
        else if constexpr (std::is_same_v<T, DeviceDescription>) return 4;
        else if constexpr (std::is_same_v<T, CameraDescription>) return 5;
        else return d.type;
      },
      dataset);
  if (std::holds_alternative<OtherDescription>(dataset) && !v.atLeast(4, 1))
    throw NatNetError("ModelDef (NatNet " + v.str() + "): dataset type " + std::to_string(type) +
                      " can be written only from NatNet 4.1 on, which sizes each dataset");
  w.i32(type);
  const Section s = beginSection(w, v);
  std::visit(Visitor{w, v}, dataset);
  endSection(w, s);
}

void writeRigidBody(PacketWriter& w, const Version& v, const RigidBodyData& b) {
  w.i32(b.id);
  w.vec3(b.position);
  w.quat(b.orientation);
  if (!v.atLeast(3, 0)) {
    w.count(b.markers.size());
    for (const auto& m : b.markers) w.vec3(m.position);
    if (v.atLeast(2, 0)) {
      for (const auto& m : b.markers) w.i32(m.id);
      for (const auto& m : b.markers) w.f32(m.size);
    }
  } else if (!b.markers.empty()) {
    throw NatNetError("FrameOfData (NatNet " + v.str() + "): rigid body " + std::to_string(b.id) +
                      " has markers, which frames carry before NatNet 3.0 only");
  }
  if (v.atLeast(2, 0)) w.f32(b.mean_error);
  if (v.atLeast(2, 6)) w.i16(b.params);
}

void writeAnalog(PacketWriter& w, const Version& v, const std::vector<AnalogData>& items) {
  w.count(items.size());
  const Section s = beginSection(w, v);
  for (const auto& a : items) {
    w.i32(a.id);
    w.count(a.channels.size());
    for (const auto& c : a.channels) {
      w.count(c.size());
      for (float x : c) w.f32(x);
    }
  }
  endSection(w, s);
}

void writeFrame(PacketWriter& w, const Version& v, const FrameOfData& f) {
  w.i32(f.frame_number);
  w.count(f.marker_sets.size());
  Section s = beginSection(w, v);
  for (const auto& set : f.marker_sets) {
    w.string(set.name);
    w.count(set.markers.size());
    for (const auto& m : set.markers) w.vec3(m);
  }
  endSection(w, s);
  w.count(f.other_markers.size());
  s = beginSection(w, v);
  for (const auto& m : f.other_markers) w.vec3(m);
  endSection(w, s);
  w.count(f.rigid_bodies.size());
  s = beginSection(w, v);
  for (const auto& b : f.rigid_bodies) writeRigidBody(w, v, b);
  endSection(w, s);
  if (v.atLeast(2, 1)) {
    w.count(f.skeletons.size());
    s = beginSection(w, v);
    for (const auto& sk : f.skeletons) {
      w.i32(sk.id);
      w.count(sk.bones.size());
      for (const auto& b : sk.bones) writeRigidBody(w, v, b);
    }
    endSection(w, s);
  }
  if (v.atLeast(4, 1)) {
    w.i32(f.asset_count);
    w.count(f.assets.size());
    w.bytes(f.assets);
  }
  if (v.atLeast(2, 3)) {
    w.count(f.labelled_markers.size());
    s = beginSection(w, v);
    for (const auto& m : f.labelled_markers) {
      w.i32(m.id);
      w.vec3(m.position);
      w.f32(m.size);
      if (v.atLeast(2, 6)) w.i16(m.params);
      if (v.atLeast(3, 0)) w.f32(m.residual);
    }
    endSection(w, s);
  }
  if (v.atLeast(2, 9)) writeAnalog(w, v, f.force_plates);
  if (v.atLeast(2, 11)) writeAnalog(w, v, f.devices);
  w.u32(f.timecode);
  w.u32(f.timecode_subframe);
  if (v.atLeast(2, 7)) w.f64(f.timestamp);
  else w.f32(static_cast<float>(f.timestamp));
  if (v.atLeast(3, 0)) {
    w.u64(f.mid_exposure_ticks);
    w.u64(f.data_received_ticks);
    w.u64(f.transmit_ticks);
  }
  if (v.atLeast(4, 1)) {
    w.u32(f.precision_seconds);
    w.u32(f.precision_fraction);
  }
  w.i16(f.params);
  w.i32(f.end_tag);
}

Version checked(Version v) {
  if (!v.atLeast(Protocol::kOldest.major(), Protocol::kOldest.minor()))
    throw std::invalid_argument("NatNet " + v.str() + " is not supported: expected 2.0 or later");
  return v.atLeast(Protocol::kNewest.major(), Protocol::kNewest.minor()) ? Protocol::kNewest : v;
}

}  // namespace

NatNetEncoder::NatNetEncoder(Version version) : version_(checked(version)) {}

void NatNetEncoder::encodeFrame(const FrameOfData& frame, std::vector<std::uint8_t>& out) const {
  out.clear();
  PacketWriter w(out);
  const std::uint16_t id = static_cast<std::uint16_t>(MessageId::FrameOfData);
  const std::size_t at = begin(w, id);
  writeFrame(w, version_, frame);
  finish(w, at, id);
}

void NatNetEncoder::encode(const Packet& packet, std::vector<std::uint8_t>& out) const {
  out.clear();
  PacketWriter w(out);
  const std::size_t at = begin(w, packet.id);
  struct Visitor {
    PacketWriter& w;
    const Version& v;
    void operator()(const Sender& s) const {
      writeSender(w, s);
      w.bytes(s.extra);
    }
    void operator()(const ServerInfo& s) const {
      writeSender(w, s.sender);
      if (s.has_connection_info) {
        w.u64(s.clock_frequency_hz);
        w.u16(s.data_port);
        w.u8(s.multicast);
        w.bytes(s.multicast_group.data(), 4);
      }
      w.bytes(s.extra);
    }
    void operator()(const TextMessage& t) const {
      w.bytes(t.text.data(), t.text.size());
      if (t.terminated) w.u8(0);
      w.bytes(t.tail);
    }
    void operator()(const ModelDefinitions& m) const {
      w.count(m.datasets.size());
      for (const auto& d : m.datasets) writeDataset(w, v, d);
    }
    void operator()(const FrameOfData& f) const { writeFrame(w, v, f); }
    void operator()(const EchoRequest& e) const { w.u64(e.client_stamp); }
    void operator()(const EchoResponse& e) const {
      w.u64(e.client_stamp);
      w.u64(e.server_stamp);
    }
    void operator()(const RawPayload& r) const { w.bytes(r.bytes); }
  };
  std::visit(Visitor{w, version_}, packet.body);
  finish(w, at, packet.id);
}

void NatNetEncoder::connect(const Sender& client, std::vector<std::uint8_t>& out) {
  NatNetEncoder().encode(Packet{static_cast<std::uint16_t>(MessageId::Connect), client}, out);
}

void NatNetEncoder::request(const std::string& text, std::vector<std::uint8_t>& out) {
  TextMessage t;
  t.text = text;
  NatNetEncoder().encode(Packet{static_cast<std::uint16_t>(MessageId::Request), t}, out);
}

void NatNetEncoder::requestModelDefinitions(std::vector<std::uint8_t>& out) {
  NatNetEncoder().encode(Packet{static_cast<std::uint16_t>(MessageId::RequestModelDef), RawPayload{}}, out);
}

void NatNetEncoder::echoRequest(std::uint64_t client_stamp, std::vector<std::uint8_t>& out) {
  NatNetEncoder().encode(Packet{static_cast<std::uint16_t>(MessageId::EchoRequest), EchoRequest{client_stamp}}, out);
}

void NatNetEncoder::keepAlive(std::vector<std::uint8_t>& out) {
  NatNetEncoder().encode(Packet{static_cast<std::uint16_t>(MessageId::KeepAlive), RawPayload{}}, out);
}

void NatNetEncoder::responseFloat(float value, std::vector<std::uint8_t>& out) {
  out.clear();
  PacketWriter w(out);
  const std::uint16_t id = static_cast<std::uint16_t>(MessageId::Response);
  const std::size_t at = begin(w, id);
  w.f32(value);
  finish(w, at, id);
}

void NatNetEncoder::responseInt(std::int32_t value, std::vector<std::uint8_t>& out) {
  out.clear();
  PacketWriter w(out);
  const std::uint16_t id = static_cast<std::uint16_t>(MessageId::Response);
  const std::size_t at = begin(w, id);
  w.i32(value);
  finish(w, at, id);
}

}  // namespace aspace::acquisition::natnet
