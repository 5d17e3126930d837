#include "aspace/acquisition/natnet/NatNetFrameSource.h"

#include <arpa/inet.h>
#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace aspace::acquisition::natnet {
namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

NatNetSourceOptions withDefaults(NatNetSourceOptions o) {
  if (o.server.port == 0) o.server.port = Protocol::kCommandPort;
  return o;
}

std::uint32_t localAddress(const NatNetSourceOptions& o) {
  return o.local_interface.empty() ? htonl(INADDR_ANY) : Ipv4Endpoint::host(o.local_interface).address;
}

// The interface to join the multicast group on: --local, else the one the route to the server leaves
// by (on a host with several networks the default interface is often not the capture network's).
std::uint32_t joinAddress(const NatNetSourceOptions& o) {
  if (!o.local_interface.empty()) return Ipv4Endpoint::host(o.local_interface).address;
  const std::uint32_t towards = UdpSocket::localAddressTowards(o.server);
  return towards != 0 ? towards : htonl(INADDR_ANY);
}

}  // namespace

NatNetFrameSource::NatNetFrameSource(NatNetSourceOptions options)
    : options_(withDefaults(std::move(options))),
      client_(relay_,
              [this](std::span<const std::uint8_t> packet) {
                command_.sendTo(packet, options_.server);
                // A unicast server sends frames where a client's keep-alives come from: say it from
                // the data socket too.
                const bool keepalive = packet.size() >= 2 && packet[0] == static_cast<std::uint8_t>(MessageId::KeepAlive) &&
                                       packet[1] == 0;
                if (keepalive && data_.isOpen() && !client_.serverInfo().multicast) data_.sendTo(packet, options_.server);
              },
              options_.server.str(), options_.client),
      buffer_(Protocol::kMaxPacketBytes + 1) {
  // Replies (and unicast frames, from some servers) come back to this socket's ephemeral port.
  command_.setReceiveBuffer(options_.receive_buffer_bytes);
  command_.bind({localAddress(options_), 0});
  if (!options_.multicast_group.empty() && !Ipv4Endpoint::host(options_.multicast_group).isMulticast())
    throw std::invalid_argument("--multicast '" + options_.multicast_group + "': expected an IPv4 multicast address (224.0.0.0-239.255.255.255)");
}

NatNetFrameSource::~NatNetFrameSource() { stop(); }

void NatNetFrameSource::stop() {
  stopped_ = true;
  command_.close();
  data_.close();
}

SourceCounters NatNetFrameSource::counters() const {
  SourceCounters c = client_.sourceCounters();
  c.errors += socket_errors_;
  return c;
}

void NatNetFrameSource::openDataSocket() {
  data_generation_ = client_.serverInfoGeneration();
  const ServerInfo& info = client_.serverInfo();
  // A 2.x server does not say where its frames go: Motive's defaults then.
  const bool multicast = !options_.multicast_group.empty() || !info.has_connection_info || info.multicast != 0;
  const std::uint16_t port = info.has_connection_info && info.data_port != 0 ? info.data_port : Protocol::kDataPort;
  std::uint32_t group = 0;
  if (multicast) {
    if (!options_.multicast_group.empty()) group = Ipv4Endpoint::host(options_.multicast_group).address;
    else if (info.has_connection_info) std::memcpy(&group, info.multicast_group.data(), 4);
    else group = Ipv4Endpoint::host(Protocol::kMulticastGroup).address;
  }
  const std::string path = multicast ? Ipv4Endpoint{group, port}.str() + " (multicast)" : "unicast";
  if (path == data_path_ && data_.isOpen()) return;
  UdpSocket socket;
  socket.setReuseAddress(true);  // other clients on this host may share the multicast port
  granted_rcvbuf_ = socket.setReceiveBuffer(options_.receive_buffer_bytes);
  if (multicast) {
    // Bound to the group itself, so only that group's datagrams arrive on it.
    socket.bind({group, port});
    socket.joinMulticast(group, joinAddress(options_));
  } else {
    socket.bind({localAddress(options_), 0});
  }
  data_ = std::move(socket);
  data_path_ = multicast ? path : "unicast to " + data_.localEndpoint().str() + " and " + command_.localEndpoint().str();
}

void NatNetFrameSource::drain(UdpSocket& socket) {
  // Bounded per call, so one flooded socket cannot starve the other or the loop's own work.
  for (int k = 0; k < 256; ++k) {
    bool truncated = false;
    std::ptrdiff_t n = -1;
    try {
      n = socket.receive({buffer_.data(), buffer_.size()}, nullptr, &truncated);
    } catch (const UdpError&) {
      ++socket_errors_;
      return;
    }
    if (n < 0) return;
    const std::int64_t arrival = nowNs();
    if (truncated) {
      ++socket_errors_;  // longer than any UDP payload can be: not NatNet
      continue;
    }
    client_.consume({buffer_.data(), static_cast<std::size_t>(n)}, arrival);
  }
}

FrameSource::PumpResult NatNetFrameSource::pump(FrameSink& sink, int timeout_ms) {
  if (stopped_) return PumpResult::Ended;
  relay_.target = &sink;
  relay_.delivered = false;
  const std::int64_t deadline = nowNs() + std::int64_t(std::max(timeout_ms, 0)) * 1'000'000;
  while (true) {
    const std::int64_t now = nowNs();
    const std::int64_t next = client_.tick(now);
    if (client_.serverInfoGeneration() != data_generation_) {
      try {
        openDataSocket();
      } catch (const UdpError& e) {
        // Nothing received yet: the user must fix it (a wrong --local, say). Later: say so and retry.
        if (client_.counters().frames == 0) throw;
        sink.onSourceState(proto::SOURCE_DISCONNECTED, std::string(e.what()) + "; retrying");
        relay_.delivered = true;
      }
    }
    if (relay_.delivered) return PumpResult::Delivered;
    const std::int64_t until = std::min(deadline, next);
    if (now >= deadline) return PumpResult::Idle;
    pollfd fds[2] = {{command_.fd(), POLLIN, 0}, {data_.fd(), POLLIN, 0}};
    const int nfds = data_.isOpen() ? 2 : 1;
    const std::int64_t wait_ns = std::max<std::int64_t>(0, until - now);
    const timespec ts{static_cast<time_t>(wait_ns / 1'000'000'000), static_cast<long>(wait_ns % 1'000'000'000)};
    const int ready = ::ppoll(fds, nfds, &ts, nullptr);
    if (ready > 0) {
      if (fds[0].revents & POLLIN) drain(command_);
      if (nfds == 2 && (fds[1].revents & POLLIN)) drain(data_);
    }
    if (relay_.delivered) return PumpResult::Delivered;
  }
}

}  // namespace aspace::acquisition::natnet
