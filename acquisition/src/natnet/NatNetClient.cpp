#include "aspace/acquisition/natnet/NatNetClient.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "aspace/acquisition/natnet/NatNetEncoder.h"

namespace aspace::acquisition::natnet {
namespace {

std::int64_t seconds(double s) { return static_cast<std::int64_t>(s * 1e9); }

std::string groupText(const std::array<std::uint8_t, 4>& g) {
  return std::to_string(g[0]) + "." + std::to_string(g[1]) + "." + std::to_string(g[2]) + "." + std::to_string(g[3]);
}

}  // namespace

NatNetClient::NatNetClient(FrameSink& sink, SendCommand send, std::string server, NatNetClientOptions options)
    : sink_(&sink), send_(std::move(send)), server_(std::move(server)), options_(std::move(options)) {
  out_.reserve(512);
}

void NatNetClient::reset() {
  has_server_ = false;
  reported_connected_ = false;
  hold_frames_ = true;
  definitions_wanted_ = true;
  next_connect_ns_ = 0;
}

std::int64_t NatNetClient::transitNs() const {
  if (rtt_count_ == 0) return 0;
  return *std::min_element(rtt_ns_, rtt_ns_ + rtt_count_) / 2;
}

SourceCounters NatNetClient::sourceCounters() const {
  return {counters_.frames, counters_.gaps, counters_.frames_lost, counters_.malformed};
}

void NatNetClient::refuse(const std::string& why) {
  ++counters_.malformed;
  last_error_ = why;
}

void NatNetClient::wantDefinitions() {
  if (definitions_wanted_) return;
  definitions_wanted_ = true;
  next_definitions_ns_ = 0;  // at the next tick
}

std::int64_t NatNetClient::tick(std::int64_t now_ns) {
  if (!announced_) {
    announced_ = true;
    sink_->onSourceState(proto::SOURCE_DISCONNECTED, "waiting for NatNet server " + server_);
  }
  if (has_server_ && now_ns - last_packet_ns_ > seconds(options_.silence_s)) {
    // Motive stopped, restarted, or the network went: say so and connect again. The frame-number
    // baseline is kept, so a restarted timeline is a new pass rather than time running backwards.
    reset();
    ++counters_.reconnects;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", options_.silence_s);
    sink_->onSourceState(proto::SOURCE_DISCONNECTED,
                         "no packets from NatNet server " + server_ + " for " + buf + " s; reconnecting");
  }
  std::int64_t next = now_ns + seconds(options_.retry_s);
  if (!has_server_) {
    if (now_ns >= next_connect_ns_) {
      Sender me;
      me.setName(options_.client_name);
      me.app_version = options_.version;
      me.natnet_version = options_.version;
      NatNetEncoder::connect(me, out_);
      send(out_);
      next_connect_ns_ = now_ns + seconds(options_.retry_s);
    }
    next = std::min(next, next_connect_ns_);
  } else {
    if (definitions_wanted_ && now_ns >= next_definitions_ns_) {
      NatNetEncoder::requestModelDefinitions(out_);
      send(out_);
      next_definitions_ns_ = now_ns + seconds(options_.retry_s);
    }
    if (definitions_wanted_) next = std::min(next, next_definitions_ns_);
    if (rate_requests_ < 3 && !(rate_hz_ > 0 && !rate_pending_) && now_ns >= next_rate_ns_) {
      NatNetEncoder::request("FrameRate", out_);
      send(out_);
      rate_pending_ = true;
      ++rate_requests_;
      next_rate_ns_ = now_ns + seconds(options_.retry_s);
      if (rate_deadline_ns_ == 0) rate_deadline_ns_ = now_ns + seconds(options_.rate_wait_s);
    }
    if (now_ns >= next_echo_ns_) {
      NatNetEncoder::echoRequest(static_cast<std::uint64_t>(now_ns), out_);
      send(out_);
      next_echo_ns_ = now_ns + seconds(options_.echo_interval_s);
    }
    next = std::min(next, next_echo_ns_);
    const bool unicast = options_.unicast || (server_info_.has_connection_info && server_info_.multicast == 0);
    if (unicast && now_ns >= next_keepalive_ns_) {
      NatNetEncoder::keepAlive(out_);
      send(out_);
      next_keepalive_ns_ = now_ns + seconds(options_.keepalive_interval_s);
    }
    next = std::min(next, last_packet_ns_ + seconds(options_.silence_s) + 1);
  }
  maybeDescribe(now_ns);
  return next;
}

void NatNetClient::consume(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns) {
  ++counters_.packets;
  std::uint16_t id = 0;
  try {
    id = NatNetDecoder::messageId(datagram);
  } catch (const NatNetError& e) {
    return refuse(e.what());
  }
  switch (static_cast<MessageId>(id)) {
    case MessageId::ServerInfo: onServerInfo(datagram); break;
    case MessageId::ModelDef: onDefinitions(datagram); break;
    case MessageId::FrameOfData: onFrame(datagram, arrival_ns); break;
    case MessageId::Response: onResponse(datagram); break;
    case MessageId::EchoResponse: onEcho(datagram, arrival_ns); break;
    case MessageId::UnrecognizedRequest:
      // The server did not understand our request (an old one asked for its FrameRate).
      if (rate_pending_) rate_pending_ = false, rate_requests_ = 3;
      ++counters_.ignored;
      break;
    default: ++counters_.ignored; break;
  }
  if (has_server_) last_packet_ns_ = std::max(last_packet_ns_, arrival_ns);
  maybeDescribe(arrival_ns);
}

void NatNetClient::onServerInfo(std::span<const std::uint8_t> datagram) {
  ServerInfo info;
  try {
    info = decoder_.decodeServerInfo(datagram);
  } catch (const NatNetError& e) {
    return refuse(e.what());
  }
  const Version& v = info.sender.natnet_version;
  if (!v.atLeast(Protocol::kOldest.major(), Protocol::kOldest.minor()))
    return refuse("ServerInfo: the server speaks NatNet " + v.str() + ", expected 2.0 or later");
  decoder_.setVersion(v);
  server_info_ = info;
  ++server_generation_;
  has_server_ = true;
  if (reported_connected_) return;
  reported_connected_ = true;
  hold_frames_ = true;
  wantDefinitions();
  next_definitions_ns_ = 0;
  rate_requests_ = 0;
  rate_pending_ = false;
  next_rate_ns_ = 0;
  rate_deadline_ns_ = 0;
  std::string where;
  if (info.has_connection_info)
    where = std::string("; frames ") + (info.multicast ? "multicast to " + groupText(info.multicast_group) : "unicast") +
            ", data port " + std::to_string(info.data_port) + "; clock " + std::to_string(info.clock_frequency_hz) + " Hz";
  sink_->onSourceState(proto::SOURCE_CONNECTED, "connected: " + info.sender.name() + " " + info.sender.app_version.str() +
                                                    " (NatNet " + v.str() + ") at " + server_ + where);
}

void NatNetClient::onDefinitions(std::span<const std::uint8_t> datagram) {
  if (!has_server_) {
    ++counters_.ignored;  // its layout depends on a version we do not know yet
    return;
  }
  ModelDefinitions defs;
  try {
    defs = decoder_.decodeModelDefinitions(datagram);
  } catch (const NatNetError& e) {
    return refuse(e.what());
  }
  ++counters_.definitions;
  definitions_wanted_ = false;
  NatNetMarkerLayout next(defs);
  if (next.empty()) {
    last_error_ = "ModelDef: the server describes no markers (no marker set, rigid body or skeleton); waiting";
    return;
  }
  if (!has_layout_ || !next.sameAs(layout_)) layout_ = std::move(next);
  has_layout_ = true;
}

void NatNetClient::onResponse(std::span<const std::uint8_t> datagram) {
  if (!rate_pending_ || datagram.size() != Protocol::kHeaderBytes + 4) {
    ++counters_.ignored;
    return;
  }
  rate_pending_ = false;
  const std::uint8_t* b = datagram.data() + Protocol::kHeaderBytes;
  const std::uint32_t bits = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
  float hz;
  std::memcpy(&hz, &bits, 4);
  if (std::isfinite(hz) && hz > 0 && hz <= 100000) rate_hz_ = hz;
  else last_error_ = "Response to FrameRate: expected a positive rate, found " + std::to_string(hz);
}

void NatNetClient::onEcho(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns) {
  EchoResponse e;
  try {
    const Packet p = decoder_.decode(datagram);
    e = std::get<EchoResponse>(p.body);
  } catch (const NatNetError& err) {
    return refuse(err.what());
  }
  // The stamp is whatever the packet says: compared unsigned, so a hostile one cannot overflow.
  const std::uint64_t arrival = static_cast<std::uint64_t>(arrival_ns);
  if (arrival_ns < 0 || e.client_stamp > arrival || arrival - e.client_stamp > static_cast<std::uint64_t>(seconds(1.0)))
    return;  // not one of ours, or from before a restart
  const std::int64_t rtt = static_cast<std::int64_t>(arrival - e.client_stamp);
  rtt_ns_[rtt_next_] = rtt;
  rtt_next_ = (rtt_next_ + 1) % 8;
  rtt_count_ = std::min(rtt_count_ + 1, 8);
}

void NatNetClient::noteRate(double timestamp_s, std::int32_t frame_number) {
  const bool next = static_cast<std::uint32_t>(frame_number) == static_cast<std::uint32_t>(last_timestamp_frame_) + 1u;
  if (has_timestamp_ && next && timestamp_s > last_timestamp_s_) {
    const double hz = 1.0 / (timestamp_s - last_timestamp_s_);
    if (std::isfinite(hz) && hz <= 100000) rate_from_frames_hz_ = std::round(hz * 1000.0) / 1000.0;
  }
  has_timestamp_ = true;
  last_timestamp_s_ = timestamp_s;
  last_timestamp_frame_ = frame_number;
}

void NatNetClient::maybeDescribe(std::int64_t now_ns) {
  // After a (re)connection frames wait for the definitions asked for then: ids may have changed.
  if (!has_server_ || !has_layout_ || (hold_frames_ && definitions_wanted_)) return;
  double rate = rate_hz_;
  if (!(rate > 0)) {
    const bool waited = rate_requests_ >= 3 || (rate_deadline_ns_ != 0 && now_ns >= rate_deadline_ns_);
    if (!waited || !(rate_from_frames_hz_ > 0)) return;
    rate = rate_from_frames_hz_;
  }
  const std::string subject = layout_.skeletons().empty() ? "" : layout_.skeletons().front();
  const bool same = counters_.descriptors > 0 && descriptor_.rate_hz() == rate && descriptor_.subject() == subject &&
                    descriptor_.labels_size() == static_cast<int>(layout_.labels().size()) &&
                    std::equal(layout_.labels().begin(), layout_.labels().end(), descriptor_.labels().begin());
  if (!same) {
    descriptor_.Clear();
    descriptor_.set_source(proto::SOURCE_DEVICE);
    descriptor_.set_source_name("natnet " + server_);
    for (const auto& l : layout_.labels()) descriptor_.add_labels(l);
    descriptor_.set_rate_hz(rate);
    descriptor_.set_units("m");
    descriptor_.set_up_axis(options_.up_axis);
    descriptor_.set_subject(subject);
    descriptor_.set_source_rate_hz(rate);
    descriptor_.set_frame_count(0);
    descriptor_.set_looping(false);
    ++counters_.descriptors;
    sink_->onDescriptor(descriptor_);
  }
  hold_frames_ = false;
}

std::int64_t NatNetClient::captureNs(const FrameOfData& f, std::int64_t arrival_ns) const {
  // Camera mid-exposure to transmit, on the server's clock (a difference of two close ticks, so
  // the two clocks' drift does not matter), then the one-way transit: the exposure on our clock.
  const std::uint64_t hz = server_info_.clock_frequency_hz;
  if (hz == 0 || f.mid_exposure_ticks == 0 || f.transmit_ticks < f.mid_exposure_ticks) return arrival_ns;
  const double server_latency_ns = double(f.transmit_ticks - f.mid_exposure_ticks) * 1e9 / double(hz);
  if (!(server_latency_ns < 1e9)) return arrival_ns;
  return arrival_ns - static_cast<std::int64_t>(server_latency_ns) - transitNs();
}

void NatNetClient::onFrame(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns) {
  if (!has_server_ && server_generation_ == 0) {
    ++counters_.frames_early;  // no ServerInfo yet: its layout version is unknown
    return;
  }
  try {
    decoder_.decodeFrame(datagram, frame_);
  } catch (const NatNetError& e) {
    return refuse(e.what());
  }
  ++counters_.frames_seen;
  const std::int32_t number = frame_.frame_number;
  if (has_frame_number_ && number == last_frame_number_) {
    // The same frame twice (a server sending to two of our addresses, a duplicating network): the
    // bus must carry it once, and it is not a restart of the timeline.
    ++counters_.duplicates;
    return;
  }
  if (has_frame_number_) {
    const std::uint32_t ahead = static_cast<std::uint32_t>(number) - (static_cast<std::uint32_t>(last_frame_number_) + 1u);
    if (ahead != 0) {
      if (ahead < 0x80000000u) {
        ++counters_.gaps;
        counters_.frames_lost += ahead;
      } else {
        // Back in time: Motive restarted or looped its take. A new pass of the server's timeline,
        // whose assets may differ.
        ++counters_.timeline_restarts;
        ++pass_;
        has_timestamp_ = false;
        wantDefinitions();
      }
    }
  }
  has_frame_number_ = true;
  last_frame_number_ = number;
  if (frame_.modelListChanged()) {
    ++counters_.models_changed;
    wantDefinitions();
  }
  noteRate(frame_.timestamp, number);
  if (hold_frames_ || !has_layout_ || counters_.descriptors == 0) {
    ++counters_.frames_early;
    return;
  }
  const NatNetMarkerLayout::FillCounts c = layout_.fill(frame_, marker_frame_);
  counters_.unlabelled_markers += static_cast<std::uint64_t>(c.unlabelled);
  counters_.unknown_markers += static_cast<std::uint64_t>(c.unknown);
  counters_.occluded_markers += static_cast<std::uint64_t>(c.occluded);
  marker_frame_.set_frame(static_cast<std::uint32_t>(counters_.frames));  // live: frames since the source began
  marker_frame_.set_pass(pass_);
  marker_frame_.set_source_frame(number);
  marker_frame_.set_time_s(frame_.timestamp);
  const std::int64_t capture = captureNs(frame_, arrival_ns);
  marker_frame_.set_capture_ns(capture);
  auto* latency = marker_frame_.mutable_latency();
  latency->set_capture_ns(capture);
  latency->set_arrived_ns(arrival_ns);
  ++counters_.frames;
  sink_->onFrame(marker_frame_);
}

}  // namespace aspace::acquisition::natnet
