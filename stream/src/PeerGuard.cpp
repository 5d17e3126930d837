#include "aspace/stream/PeerGuard.h"

#include <arpa/inet.h>
#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <set>
#include <vector>

namespace aspace::stream {

namespace {

using Clock = std::chrono::steady_clock;

struct Peer {
  int fd = -1;
  sockaddr_storage address{};  // the remote end when accepted: tells a reused descriptor apart
  socklen_t address_size = 0;
  Clock::time_point since;
  std::uint64_t excess = 0;  // bytes received beyond the refill earned so far
};

std::uint64_t bytesReceived(int fd, bool* ok) {
  tcp_info info{};
  socklen_t size = sizeof info;
  *ok = ::getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &size) == 0 &&
        size >= offsetof(tcp_info, tcpi_bytes_received) + sizeof info.tcpi_bytes_received;
  return *ok ? info.tcpi_bytes_received : 0;
}

int localPort(int fd) {
  sockaddr_storage local{};
  socklen_t size = sizeof local;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &size) != 0) return -1;
  if (local.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&local)->sin_port);
  if (local.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&local)->sin6_port);
  return -1;
}

/// Whether `fd` is still the connection accepted as `peer` (a descriptor closed by ZeroMQ can be
/// reused at once, by this socket's next peer or by any other socket of the process).
bool stillThePeer(const Peer& peer, int port) {
  sockaddr_storage now{};
  socklen_t size = sizeof now;
  return localPort(peer.fd) == port && ::getpeername(peer.fd, reinterpret_cast<sockaddr*>(&now), &size) == 0 &&
         size == peer.address_size && std::memcmp(&now, &peer.address, size) == 0;
}

std::string describe(const Peer& peer) {
  char text[INET6_ADDRSTRLEN] = "?";
  int port = 0;
  if (peer.address.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&peer.address);
    ::inet_ntop(AF_INET, &a->sin_addr, text, sizeof text);
    port = ntohs(a->sin_port);
  } else if (peer.address.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&peer.address);
    ::inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof text);
    port = ntohs(a->sin6_port);
  }
  return std::string(text) + ":" + std::to_string(port);
}

// The guard thread's view of the socket's peers: who is connected (from the monitor's events), what
// each has sent beyond its refill, and the cut and refusal reports (rate-limited, once per address).
class PeerWatch {
 public:
  PeerWatch(int port, std::atomic<std::uint64_t>& cut, std::atomic<std::uint64_t>& handshakes_failed)
      : port_(port), cut_(cut), handshakes_failed_(handshakes_failed) {}

  // One monitor event: its kind and value (a descriptor, or an error code for a failed handshake).
  void onEvent(std::uint16_t event, int descriptor) {
    if (event == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL || event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL ||
        event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) {
      // The value is an error code, not a descriptor; the connection closes next (DISCONNECTED).
      handshakes_failed_.fetch_add(1, std::memory_order_relaxed);
      if (event != ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) ++unexplained_failures_;  // the ZAP handler logs its own
      return;
    }
    if (event == ZMQ_EVENT_DISCONNECTED && unexplained_failures_ > 0) {
      --unexplained_failures_;
      reportRefused(descriptor);
    }
    peers_.erase(std::remove_if(peers_.begin(), peers_.end(), [&](const Peer& p) { return p.fd == descriptor; }), peers_.end());
    if (event == ZMQ_EVENT_ACCEPTED) {
      Peer peer;
      peer.fd = descriptor;
      peer.address_size = sizeof peer.address;
      peer.since = Clock::now();
      if (::getpeername(descriptor, reinterpret_cast<sockaddr*>(&peer.address), &peer.address_size) == 0)
        peers_.push_back(peer);
    }
  }

  // Reads each peer's count; cuts those beyond their own budget, then the largest senders until the
  // rest fit the budget of all peers together (many peers, each within its own, must not add up to
  // an unbounded whole).
  void enforce(const PeerBudget& budget, Clock::time_point now) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < peers_.size();) {
      bool ok = false;
      const std::uint64_t sent = bytesReceived(peers_[i].fd, &ok);
      if (!ok) {  // closed (by ZeroMQ, without a disconnection event: an unbind, the socket's close)
        peers_.erase(peers_.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      const auto age_ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - peers_[i].since).count();
      const std::uint64_t earned = budget.refill_bytes_per_s * static_cast<std::uint64_t>(age_ms) / 1000;
      peers_[i].excess = sent > earned ? sent - earned : 0;
      if (peers_[i].excess > budget.per_peer_bytes) {
        cut(i, sent);
        continue;
      }
      total += peers_[i].excess;
      ++i;
    }
    while (total > budget.all_peers_bytes && !peers_.empty()) {
      const auto largest = std::max_element(peers_.begin(), peers_.end(), [](const Peer& a, const Peer& b) { return a.excess < b.excess; });
      total -= largest->excess;
      cut(static_cast<std::size_t>(largest - peers_.begin()), largest->excess);
    }
  }

 private:
  void reportRefused(int descriptor) {
    const auto it = std::find_if(peers_.begin(), peers_.end(), [&](const Peer& p) { return p.fd == descriptor; });
    if (it == peers_.end()) return;
    std::string host = describe(*it);
    host.resize(host.rfind(':'));  // once per address, whatever port it reconnects from
    if (reported_.size() < 1024 && reported_.insert(host).second)
      std::cerr << "publisher: refused peer " << host << " on port " << port_
                << ": its handshake failed (no CURVE, or not this server's public key); further attempts are "
                   "counted, not logged\n";
  }

  void cut(std::size_t i, std::uint64_t sent) {
    // Shut down, never close: the descriptor is ZeroMQ's, which sees the end of the stream, drops
    // the connection's pipe and with it every subscription the peer holds.
    if (stillThePeer(peers_[i], port_)) {
      // Linger 0: when ZeroMQ closes it, the peer gets a reset at once (its sends fail), not a
      // half-closed stream it could go on writing into until its buffers fill.
      const linger abort{1, 0};
      ::setsockopt(peers_[i].fd, SOL_SOCKET, SO_LINGER, &abort, sizeof abort);
      ::shutdown(peers_[i].fd, SHUT_RDWR);
      cut_.fetch_add(1, std::memory_order_relaxed);
      ++cut_since_log_;
      const auto now = Clock::now();
      if (now - last_log_ >= std::chrono::seconds(10)) {
        std::cerr << "publisher: cut peer " << describe(peers_[i]) << " for sending " << sent
                  << " bytes of subscriptions, beyond its budget (" << cut_since_log_ << " peer(s) cut since the last report)\n";
        last_log_ = now;
        cut_since_log_ = 0;
      }
    }
    peers_.erase(peers_.begin() + static_cast<std::ptrdiff_t>(i));
  }

  int port_;
  std::atomic<std::uint64_t>& cut_;
  std::atomic<std::uint64_t>& handshakes_failed_;
  std::vector<Peer> peers_;
  Clock::time_point last_log_{};
  std::uint64_t cut_since_log_ = 0;
  int unexplained_failures_ = 0;     // handshake failures whose connection has not closed yet
  std::set<std::string> reported_;   // peer addresses whose failed handshake was logged
};

}  // namespace

PeerGuard::PeerGuard(zmq::context_t& context, zmq::socket_t& socket, int port, PeerBudget budget)
    : port_(port), budget_(budget) {
  const std::string endpoint = "inproc://aspace-peer-guard-" + std::to_string(reinterpret_cast<std::uintptr_t>(this));
  // Connections and disconnections only; the value of each event is the connection's descriptor.
  // Failed handshakes too (a peer without CURVE, with another server's key, or a client key the ZAP
  // handler refused): counted, and the first of each peer's logged.
  constexpr int kEvents = ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                          ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_AUTH;
  if (zmq_socket_monitor(socket.handle(), endpoint.c_str(), kEvents) != 0)
    throw zmq::error_t();
  socket_ = socket.handle();
  // Connected here, before any peer can arrive: the monitor's PAIR would block ZeroMQ's I/O thread
  // on an event with nobody connected to read it. The guard's thread owns it from now on.
  zmq::socket_t events(context, zmq::socket_type::pair);
  events.set(zmq::sockopt::linger, 0);
  events.set(zmq::sockopt::rcvhwm, 10000);
  events.connect(endpoint);
  thread_ = std::thread(&PeerGuard::run, this, std::move(events));
}

PeerGuard::~PeerGuard() {
  zmq_socket_monitor(socket_, nullptr, 0);  // from the socket's thread, before the reader goes
  stop_ = true;
  thread_.join();
}

void PeerGuard::run(zmq::socket_t events) {
  // Read every interval: a full PAIR (10000 messages, two an event) would block ZeroMQ's I/O thread.
  PeerWatch watch(port_, cut_, handshakes_failed_);
  zmq::pollitem_t item{events.handle(), 0, ZMQ_POLLIN, 0};
  auto next_check = Clock::now();
  while (!stop_.load()) {
    try {
      zmq::poll(&item, 1, budget_.check_interval);
      zmq::message_t head, address;
      while (events.recv(head, zmq::recv_flags::dontwait)) {
        if (!head.more() || !events.recv(address) || head.size() < 6) continue;
        std::uint16_t event = 0;
        std::uint32_t fd = 0;
        std::memcpy(&event, head.data(), 2);
        std::memcpy(&fd, static_cast<const char*>(head.data()) + 2, 4);
        watch.onEvent(event, static_cast<int>(fd));
      }
    } catch (const zmq::error_t&) {
      // EINTR: go round; ETERM cannot come while the guarded socket (on this context) is open.
    }
    const auto now = Clock::now();
    if (now < next_check) continue;
    next_check = now + budget_.check_interval;
    watch.enforce(budget_, now);
  }
}

}  // namespace aspace::stream
