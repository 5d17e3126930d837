#include "aspace/stream/Subscriber.h"

#include <cerrno>
#include <stdexcept>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"

namespace aspace::stream {

Subscriber::Subscriber(zmq::context_t& context, SubscriberOptions options) : socket_(context, zmq::socket_type::sub) {
  socket_.set(zmq::sockopt::rcvhwm, options.receive_hwm);
  socket_.set(zmq::sockopt::linger, 0);  // nothing of ours to flush
}

void Subscriber::connect(std::string_view endpoint) {
  const std::string address = Endpoint::normalise(endpoint);
  try {
    socket_.connect(address);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot connect subscriber to " + address + ": " + e.what());
  }
}

void Subscriber::subscribe(std::string_view prefix) { socket_.set(zmq::sockopt::subscribe, prefix); }

ReceiveStatus Subscriber::receive(Envelope& out, int timeout_ms) {
  const std::int64_t deadline = MonotonicClock::nowNs() + std::int64_t(timeout_ms) * 1'000'000;
  for (;;) {
    try {
      // Drain whatever is queued before waiting.
      if (!socket_.recv(topic_, zmq::recv_flags::dontwait)) {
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
