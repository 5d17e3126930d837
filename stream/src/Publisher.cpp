#include "aspace/stream/Publisher.h"

#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/TransportSecurity.h"
#include "aspace/stream/WireLimits.h"

namespace aspace::stream {

Publisher::Publisher(zmq::context_t& context, std::string_view endpoint, PublisherOptions options)
    : socket_(context, zmq::socket_type::xpub) {
  const std::string address = Endpoint::normalise(endpoint);
  socket_.set(zmq::sockopt::sndhwm, options.send_hwm);
  socket_.set(zmq::sockopt::linger, options.linger_ms);
  socket_.set(zmq::sockopt::xpub_verbose, 1);  // see every subscriber's subscription, not only the first
  socket_.set(zmq::sockopt::maxmsgsize, WireLimits::kMaxSubscriptionBytes);  // what peers send: subscriptions
  TransportSecurity::prepareBind(socket_, address);
  try {
    socket_.bind(address);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot bind publisher to " + address + ": " + e.what());
  }
  endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  if (endpoint_.starts_with("tcp://")) {
    PeerBudget budget;
    budget.per_peer_bytes = WireLimits::kMaxPeerBytes;
    budget.all_peers_bytes = WireLimits::kMaxAllPeersBytes;
    budget.refill_bytes_per_s = WireLimits::kPeerRefillBytesPerSecond;
    guard_ = std::make_unique<PeerGuard>(context, socket_, std::stoi(endpoint_.substr(endpoint_.rfind(':') + 1)), budget);
  }
}

bool Publisher::sendRaw(std::string_view topic, std::string_view payload) {
  try {
    if (!socket_.send(zmq::const_buffer(topic.data(), topic.size()), zmq::send_flags::sndmore | zmq::send_flags::dontwait) ||
        !socket_.send(zmq::const_buffer(payload.data(), payload.size()), zmq::send_flags::dontwait)) {
      ++counters_.send_failures;
      return false;
    }
  } catch (const zmq::error_t& e) {
    // Only an interrupted send is an ordinary failure (counted, the caller goes on); anything else
    // (a closed context, a socket in the wrong state) is a bug or a shutdown the caller must see.
    if (e.num() != EINTR) throw std::runtime_error("publisher " + endpoint_ + ": send failed: " + e.what());
    ++counters_.send_failures;
    return false;
  }
  ++counters_.sent;
  return true;
}

namespace {
constexpr int kNoticesPerCall = 4096;
}  // namespace

int Publisher::pollSubscriptions(int timeout_ms) {
  int subscribed = 0;
  zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
  try {
    if (zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) <= 0) return 0;
    zmq::message_t notice;
    // A bounded number a call: a peer flooding subscriptions must not keep the caller (the online
    // stage's loop) from its frames; what is left is read on the next call.
    bool dropped = false;
    for (int n = 0; n < kNoticesPerCall && socket_.recv(notice, zmq::recv_flags::dontwait); ++n) {
      if (dropped) continue;  // queued by the peers just dropped: their subscriptions went with them
      if (notice.size() >= 1) {
        const auto first = static_cast<const unsigned char*>(notice.data())[0];
        // Verbose for subscriptions (every peer's), not for unsubscriptions: ZeroMQ reports one
        // only when no peer holds the prefix any more, so the set below is what the socket holds.
        const std::string prefix(static_cast<const char*>(notice.data()) + 1, notice.size() - 1);
        if (first == 1) {
          ++counters_.subscriptions;
          ++subscribed;
          subscribed_.insert(prefix);
        } else if (first == 0) {
          ++counters_.unsubscriptions;
          subscribed_.erase(prefix);
        }
      }
      if (subscribed_.size() > WireLimits::kMaxSubscriptions) {
        dropPeers();
        dropped = true;
      }
    }
    counters_.distinct_subscriptions = subscribed_.size();
  } catch (const zmq::error_t& e) {
    // EINTR during shutdown: the caller's loop checks ShutdownSignal.
    if (e.num() != EINTR) throw std::runtime_error("publisher " + endpoint_ + ": reading subscriptions failed: " + e.what());
  }
  return subscribed;
}

void Publisher::dropPeers() {
  // ZeroMQ keeps every subscription and does not say whose it is: the only bound is to let go of
  // every connection. Subscribers reconnect (100 ms) and subscribe again; a gap shows what they missed.
  ++counters_.peer_drops;
  subscribed_.clear();
  try {
    socket_.unbind(endpoint_);
  } catch (const zmq::error_t&) {
  }
  for (int attempt = 0;; ++attempt) {
    try {
      socket_.bind(endpoint_);  // the port just released: it may take a moment to be free again
      return;
    } catch (const zmq::error_t& e) {
      if (e.num() != EADDRINUSE || attempt >= 400)
        throw std::runtime_error("cannot bind publisher to " + endpoint_ + " again after dropping its peers: " + e.what());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace aspace::stream
