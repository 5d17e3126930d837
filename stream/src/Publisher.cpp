#include "aspace/stream/Publisher.h"

#include <stdexcept>

#include "aspace/stream/Endpoint.h"

namespace aspace::stream {

Publisher::Publisher(zmq::context_t& context, std::string_view endpoint, PublisherOptions options)
    : socket_(context, zmq::socket_type::xpub) {
  const std::string address = Endpoint::normalise(endpoint);
  socket_.set(zmq::sockopt::sndhwm, options.send_hwm);
  socket_.set(zmq::sockopt::linger, options.linger_ms);
  socket_.set(zmq::sockopt::xpub_verbose, 1);  // see every subscriber's subscription, not only the first
  try {
    socket_.bind(address);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot bind publisher to " + address + ": " + e.what());
  }
  endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
}

bool Publisher::sendRaw(std::string_view topic, std::string_view payload) {
  try {
    if (!socket_.send(zmq::const_buffer(topic.data(), topic.size()), zmq::send_flags::sndmore | zmq::send_flags::dontwait) ||
        !socket_.send(zmq::const_buffer(payload.data(), payload.size()), zmq::send_flags::dontwait)) {
      ++counters_.send_failures;
      return false;
    }
  } catch (const zmq::error_t&) {
    ++counters_.send_failures;
    return false;
  }
  ++counters_.sent;
  return true;
}

int Publisher::pollSubscriptions(int timeout_ms) {
  int subscribed = 0;
  zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
  try {
    if (zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) <= 0) return 0;
    zmq::message_t notice;
    while (socket_.recv(notice, zmq::recv_flags::dontwait)) {
      if (notice.size() >= 1) {
        const auto first = static_cast<const unsigned char*>(notice.data())[0];
        if (first == 1) {
          ++counters_.subscriptions;
          ++subscribed;
        } else if (first == 0) {
          ++counters_.unsubscriptions;
        }
      }
    }
  } catch (const zmq::error_t&) {
    // EINTR during shutdown: the caller's loop checks ShutdownSignal.
  }
  return subscribed;
}

}  // namespace aspace::stream
