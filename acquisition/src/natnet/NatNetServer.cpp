#include "aspace/acquisition/natnet/NatNetServer.h"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "aspace/acquisition/natnet/NatNetDecoder.h"
#include "aspace/acquisition/natnet/NatNetEncoder.h"

namespace aspace::acquisition::natnet {
namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr std::int32_t kSkeletonId = 1;

double servedRate(const Recording& r, const NatNetServerOptions& o) {
  if (o.rate_hz < 0 || !std::isfinite(o.rate_hz))
    throw std::invalid_argument("--rate " + std::to_string(o.rate_hz) + ": expected a positive frame rate");
  return o.rate_hz > 0 ? o.rate_hz : r.rate();
}

std::string assetName(const Recording& r, const NatNetServerOptions& o) {
  std::string name = !o.asset.empty() ? o.asset : !r.subject.empty() ? r.subject : std::filesystem::path(r.file).stem().string();
  for (char& c : name)
    if (c == ':' || c == '\0') c = '_';
  return name.empty() ? "Subject" : name;
}

// A recording's label without a subject prefix of its own ("Bob:LASI" -> "LASI").
std::string bareLabel(const std::string& label) {
  const auto colon = label.rfind(':');
  return colon == std::string::npos ? label : label.substr(colon + 1);
}

}  // namespace

NatNetServer::NatNetServer(const Recording& recording, NatNetServerOptions options)
    : options_(std::move(options)), source_(recording, servedRate(recording, options_)) {
  if (!(options_.speed > 0) || !std::isfinite(options_.speed))
    throw std::invalid_argument("--speed " + std::to_string(options_.speed) + ": expected a positive factor");
  if (options_.max_markers < 0) throw std::invalid_argument("--markers: expected 0 (all) or more");
  if (options_.clock_hz == 0) throw std::invalid_argument("clock frequency must be positive");
  if (options_.max_clients == 0) options_.max_clients = 1;
  // Validates the version (2.0-4.1) before anything is bound.
  (void)NatNetEncoder(options_.version);
  asset_ = assetName(recording, options_);
  turn_ = recording.declared_up_axis == 'z' || recording.declared_up_axis == 'x' ? recording.declared_up_axis : 0;

  const auto& all = source_.resampled().labels;
  const std::size_t n = options_.max_markers > 0 ? std::min<std::size_t>(options_.max_markers, all.size()) : all.size();
  for (std::size_t k = 0; k < n; ++k) labels_.push_back(bareLabel(all[k]));

  // Motive's descriptions of a marker-based subject: the skeleton, its marker set, and "all".
  SkeletonDescription skeleton;
  skeleton.name = asset_;
  skeleton.id = kSkeletonId;
  definitions_.datasets.push_back(skeleton);
  definitions_.datasets.push_back(MarkerSetDescription{asset_, labels_});
  MarkerSetDescription all_set{"all", {}};
  for (const auto& l : labels_) all_set.markers.push_back(asset_ + "_" + l);
  definitions_.datasets.push_back(all_set);

  const Ipv4Endpoint local = Ipv4Endpoint::host(options_.local);
  group_ = Ipv4Endpoint::parse(options_.group, options_.data_port);
  group_.port = options_.data_port;
  if (options_.multicast && !group_.isMulticast())
    throw std::invalid_argument("--multicast '" + options_.group + "': expected an IPv4 multicast address");
  command_.bind({local.address, options_.command_port});
  if (options_.multicast) {
    data_.setMulticastInterface(local.address);
    data_.setMulticastLoop(true);  // clients on this host (loopback tests) hear it too
    data_.setMulticastTtl(options_.multicast_ttl);
    data_.bind({local.address, 0});
  }

  info_.sender.setName("aspace natnet-serve");
  info_.sender.app_version = Version(0, 1, 0, 0);
  info_.sender.natnet_version = options_.version;
  info_.has_connection_info = options_.version.atLeast(3, 0);  // 2.x servers sent sSender alone
  info_.clock_frequency_hz = options_.clock_hz;
  info_.data_port = options_.data_port;
  info_.multicast = options_.multicast ? 1 : 0;
  std::memcpy(info_.multicast_group.data(), &group_.address, 4);
  buffer_.resize(Protocol::kMaxPacketBytes + 1);
}

std::uint64_t NatNetServer::ticks(std::int64_t ns) const {
  return static_cast<std::uint64_t>((static_cast<unsigned __int128>(ns) * options_.clock_hz) / 1'000'000'000u);
}

bool NatNetServer::anyClientReady() const {
  return std::any_of(clients_.begin(), clients_.end(), [](const Client& c) { return c.read_definitions; });
}

NatNetServer::Client& NatNetServer::client(const Ipv4Endpoint& from, std::int64_t now_ns) {
  for (Client& c : clients_)
    if (c.address == from) {
      c.last_seen_ns = now_ns;
      return c;
    }
  if (clients_.size() >= options_.max_clients) {
    const auto oldest = std::min_element(clients_.begin(), clients_.end(),
                                         [](const Client& a, const Client& b) { return a.last_seen_ns < b.last_seen_ns; });
    clients_.erase(oldest);
  }
  clients_.push_back({from, now_ns, false});
  return clients_.back();
}

void NatNetServer::answer(std::span<const std::uint8_t> packet, const Ipv4Endpoint& from, std::int64_t now_ns) {
  const NatNetDecoder decoder(options_.version);
  const NatNetEncoder encoder(options_.version);
  Packet p;
  try {
    p = decoder.decode(packet);
  } catch (const NatNetError&) {
    ++counters_.malformed;
    return;
  }
  auto reply = [&] {
    if (!command_.sendTo({out_.data(), out_.size()}, from)) ++counters_.send_failures;
  };
  switch (static_cast<MessageId>(p.id)) {
    case MessageId::Connect:
    case MessageId::Discovery:
      if (p.id == static_cast<std::uint16_t>(MessageId::Connect)) {
        ++counters_.connects;
        client(from, now_ns);
      }
      encoder.encode({static_cast<std::uint16_t>(MessageId::ServerInfo), info_}, out_);
      reply();
      return;
    case MessageId::RequestModelDef:
      client(from, now_ns).read_definitions = true;
      encoder.encode({static_cast<std::uint16_t>(MessageId::ModelDef), definitions_}, out_);
      ++counters_.definitions_sent;
      reply();
      return;
    case MessageId::Request: {
      ++counters_.requests;
      client(from, now_ns);
      const std::string& text = std::get<TextMessage>(p.body).text;
      if (text == "FrameRate") NatNetEncoder::responseFloat(static_cast<float>(source_.rate()), out_);
      else if (text == "AnalogSamplesPerMocapFrame") NatNetEncoder::responseInt(0, out_);
      else encoder.encode({static_cast<std::uint16_t>(MessageId::UnrecognizedRequest), info_.sender}, out_);
      reply();
      return;
    }
    case MessageId::EchoRequest:
      client(from, now_ns);
      encoder.encode({static_cast<std::uint16_t>(MessageId::EchoResponse),
                      EchoResponse{std::get<EchoRequest>(p.body).client_stamp, ticks(now_ns)}},
                     out_);
      reply();
      return;
    case MessageId::KeepAlive:
      // Refreshes a client that connected from this address; a keep-alive from elsewhere (a
      // client's second socket) is not a new client, or frames would go to it twice.
      for (Client& c : clients_)
        if (c.address == from) c.last_seen_ns = now_ns;
      return;
    case MessageId::Disconnect:
      std::erase_if(clients_, [&](const Client& c) { return c.address == from; });
      return;
    default: return;
  }
}

void NatNetServer::serveCommands(std::int64_t until_ns, const std::function<bool()>& stop) {
  while (true) {
    const std::int64_t now = nowNs();
    if (now >= until_ns || stop()) return;
    const std::int64_t wait = std::min<std::int64_t>(until_ns - now, 20'000'000);
    pollfd fd{command_.fd(), POLLIN, 0};
    const timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    if (::ppoll(&fd, 1, &ts, nullptr) <= 0) continue;
    for (int k = 0; k < 64; ++k) {
      Ipv4Endpoint from;
      bool truncated = false;
      std::ptrdiff_t n = -1;
      try {
        n = command_.receive({buffer_.data(), buffer_.size()}, &from, &truncated);
      } catch (const UdpError&) {
        break;
      }
      if (n < 0) break;
      if (truncated) {
        ++counters_.malformed;
        continue;
      }
      answer({buffer_.data(), static_cast<std::size_t>(n)}, from, nowNs());
    }
  }
}

void NatNetServer::frame(int k, std::uint32_t pass, FrameOfData& f) const {
  proto::MarkerFrame m;
  source_.fill(k, pass, m);
  const int n = static_cast<int>(labels_.size());
  f.frame_number = static_cast<std::int32_t>(pass * static_cast<std::uint32_t>(framesPerPass()) + k + 1);
  f.marker_sets.resize(2);
  f.marker_sets[0].name = asset_;
  f.marker_sets[1].name = "all";
  f.marker_sets[0].markers.resize(n);
  f.other_markers.clear();
  f.rigid_bodies.clear();
  f.skeletons.resize(1);
  f.skeletons[0].id = kSkeletonId;
  f.skeletons[0].bones.clear();
  f.labelled_markers.resize(n);
  for (int j = 0; j < n; ++j) {
    const bool missing = m.missing(j);
    Vec3 p{m.xyz(3 * j), m.xyz(3 * j + 1), m.xyz(3 * j + 2)};
    if (turn_ == 'z') p = {p.x, p.z, -p.y};  // quarter turn about x: Z up becomes Y up
    else if (turn_ == 'x') p = {-p.y, p.x, p.z};  // quarter turn about z: X up becomes Y up
    if (missing) p = {0, 0, 0};
    f.marker_sets[0].markers[j] = p;
    LabelledMarker& lm = f.labelled_markers[j];
    lm.id = (kSkeletonId << 16) | (j + 1);
    lm.position = p;
    lm.size = 0.014f;
    lm.params = missing ? std::int16_t(MarkerParams::kOccluded | MarkerParams::kHasModel)
                        : std::int16_t(MarkerParams::kPointCloudSolved | MarkerParams::kHasModel);
    lm.residual = missing ? 0.0f : std::max(0.0f, m.residual(j));
  }
  f.marker_sets[1].markers = f.marker_sets[0].markers;
  f.force_plates.clear();
  f.devices.clear();
  f.timecode = f.timecode_subframe = 0;
  // The take's clock, increasing across passes as Motive's does.
  f.timestamp = m.time_s() + pass * (framesPerPass() / source_.rate());
  f.params = 0;
  f.end_tag = 0;
}

void NatNetServer::sendFrame(int k, std::uint32_t pass, std::int64_t due_ns) {
  frame(k, pass, frame_);
  frame_.mid_exposure_ticks = ticks(due_ns);
  frame_.data_received_ticks = ticks(nowNs());
  const NatNetEncoder encoder(options_.version);
  frame_.transmit_ticks = ticks(nowNs());
  encoder.encodeFrame(frame_, out_);
  const std::span<const std::uint8_t> bytes(out_.data(), out_.size());
  if (options_.multicast) {
    if (!data_.sendTo(bytes, group_)) ++counters_.send_failures;
  } else {
    const std::int64_t now = nowNs();
    std::erase_if(clients_, [&](const Client& c) {
      return now - c.last_seen_ns > static_cast<std::int64_t>(options_.client_timeout_s * 1e9);
    });
    for (const Client& c : clients_)
      if (!command_.sendTo(bytes, c.address)) ++counters_.send_failures;
  }
  ++counters_.frames_sent;
}

NatNetServerCounters NatNetServer::run(const std::function<bool()>& stop) {
  if (options_.wait_client_s > 0) {
    const std::int64_t give_up = nowNs() + static_cast<std::int64_t>(options_.wait_client_s * 1e9);
    while (!anyClientReady() && nowNs() < give_up && !stop()) serveCommands(std::min(give_up, nowNs() + 10'000'000), stop);
    // The client asks for the frame rate with the definitions: answer before the first frame.
    if (anyClientReady()) serveCommands(nowNs() + 100'000'000, stop);
  }
  const double period_ns = 1e9 / (source_.rate() * options_.speed);
  const std::int64_t start = nowNs();
  std::uint64_t sent = 0;
  int k = 0;
  std::uint32_t pass = 0;
  while (!stop()) {
    const std::int64_t due = start + static_cast<std::int64_t>(std::llround(sent * period_ns));
    serveCommands(due, stop);
    if (stop()) break;
    counters_.max_late_ns = std::max(counters_.max_late_ns, nowNs() - due);
    sendFrame(k, pass, due);
    ++sent;
    if (++k == framesPerPass()) {
      if (!options_.loop) break;
      k = 0;
      ++pass;
    }
  }
  return counters_;
}

}  // namespace aspace::acquisition::natnet
