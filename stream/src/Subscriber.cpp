#include "aspace/stream/Subscriber.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <stdexcept>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/TransportSecurity.h"

namespace aspace::stream {

Subscriber::Subscriber(zmq::context_t& context, SubscriberOptions options)
    : socket_(context, zmq::socket_type::sub), monitor_(context, zmq::socket_type::pair) {
  socket_.set(zmq::sockopt::rcvhwm, options.receive_hwm);
  socket_.set(zmq::sockopt::linger, 0);  // nothing of ours to flush
  // A larger frame disconnects its sender: a protocol error, after which ZeroMQ does not reconnect
  // by itself. The monitor below sees the disconnection, and maintainConnections() connects again.
  socket_.set(zmq::sockopt::maxmsgsize, options.max_message_bytes);
  TransportSecurity::prepareConnect(socket_);  // CURVE client when a server key is configured
  static std::atomic<unsigned> instances{0};
  const std::string monitor = "inproc://aspace-subscriber-monitor-" + std::to_string(instances++);
  if (zmq_socket_monitor(socket_.handle(), monitor.c_str(), ZMQ_EVENT_DISCONNECTED) != 0)
    throw std::runtime_error("cannot monitor the subscriber socket: " + std::string(zmq_strerror(zmq_errno())));
  monitor_.set(zmq::sockopt::linger, 0);
  monitor_.connect(monitor);
}

Subscriber::~Subscriber() { zmq_socket_monitor(socket_.handle(), nullptr, 0); }

void Subscriber::connect(std::string_view endpoint) {
  const std::string address = Endpoint::normalise(endpoint);
  try {
    TransportSecurity::prepareConnect(socket_, address);  // this publisher's CURVE key, if it has its own
    socket_.connect(address);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot connect subscriber to " + address + ": " + e.what());
  }
  endpoints_.push_back(address);
}

int Subscriber::maintainConnections() {
  int renewed = 0;
  zmq::message_t event, address;
  try {
    while (monitor_.recv(event, zmq::recv_flags::dontwait)) {
      if (!event.more() || !monitor_.recv(address, zmq::recv_flags::none)) continue;
      const std::string where = address.to_string();
      // Reported for every connection lost; connecting afresh is right whatever the cause (after
      // an ordinary drop ZeroMQ would have retried anyway, after a protocol error it would not).
      if (std::find(endpoints_.begin(), endpoints_.end(), where) == endpoints_.end()) continue;
      ++disconnects_;
      zmq_disconnect(socket_.handle(), where.c_str());  // the dead session, if it is still there
      TransportSecurity::prepareConnect(socket_, where);  // options are read at connect: its own key again
      if (zmq_connect(socket_.handle(), where.c_str()) == 0) ++renewed;
    }
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;  // EINTR: the next call looks again; anything else is not ordinary
  }
  return renewed;
}

void Subscriber::subscribe(std::string_view prefix) { socket_.set(zmq::sockopt::subscribe, prefix); }
void Subscriber::unsubscribe(std::string_view prefix) { socket_.set(zmq::sockopt::unsubscribe, prefix); }

ReceiveStatus Subscriber::receive(Envelope& out, int timeout_ms) {
  const std::int64_t deadline = MonotonicClock::nowNs() + std::int64_t(timeout_ms) * 1'000'000;
  for (;;) {
    try {
      // Drain whatever is queued before waiting.
      if (!socket_.recv(topic_, zmq::recv_flags::dontwait)) {
        // Nothing queued: a moment to look for lost connections (at most every 50 ms: it is a syscall).
        if (const std::int64_t now = MonotonicClock::nowNs(); now - last_maintenance_ns_ > 50'000'000) {
          last_maintenance_ns_ = now;
          maintainConnections();
        }
        if (timeout_ms <= 0) return ReceiveStatus::Timeout;  // a drain loop's last look: no poll syscall
        const std::int64_t left_ms = (deadline - MonotonicClock::nowNs()) / 1'000'000;
        if (left_ms < 0) return ReceiveStatus::Timeout;
        zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
        if (zmq::poll(&item, 1, std::chrono::milliseconds(left_ms)) <= 0 && left_ms == 0) return ReceiveStatus::Timeout;
        continue;
      }
      if (!topic_.more()) {
        codec_.countGarbage("single-frame message, expected [topic, payload]");
        continue;
      }
      // recv of a following part never blocks: multipart messages arrive whole.
      (void)socket_.recv(payload_, zmq::recv_flags::none);
      if (payload_.more()) {
        do (void)socket_.recv(extra_, zmq::recv_flags::none);
        while (extra_.more());
        codec_.countGarbage("message with more than two frames, expected [topic, payload]");
        continue;
      }
      if (codec_.decode(topic_.to_string_view(), payload_.to_string_view(), out) == DecodeStatus::Ok)
        return ReceiveStatus::Message;
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) return ReceiveStatus::Interrupted;
      throw;
    }
  }
}

}  // namespace aspace::stream
