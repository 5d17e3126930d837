#include "aspace/stream/StateClient.h"

#include <charconv>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/TransportSecurity.h"
#include "aspace/stream/WireLimits.h"

namespace aspace::stream {

SnapshotStatus StateClient::fetch(std::string_view endpoint, std::string_view session, int timeout_ms,
                                  std::vector<Envelope>& out) {
  // A fresh DEALER per request: no stale reply from an earlier, timed-out request can be mistaken
  // for this one, and linger 0 means an absent server costs nothing on close.
  zmq::socket_t socket(context_, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 0);
  socket.set(zmq::sockopt::maxmsgsize, WireLimits::kMaxMessageBytes);  // each frame is one topic or payload
  const std::string address = Endpoint::normalise(endpoint);
  try {
    TransportSecurity::prepareConnect(socket, address);
    socket.connect(address);
    socket.send(zmq::str_buffer("SNAPSHOT"), session.empty() ? zmq::send_flags::none : zmq::send_flags::sndmore);
    if (!session.empty()) socket.send(zmq::buffer(session.data(), session.size()), zmq::send_flags::none);
    zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) <= 0) {
      error_ = "no snapshot from " + address + " within " + std::to_string(timeout_ms) + " ms";
      return SnapshotStatus::Timeout;
    }
    std::vector<zmq::message_t> reply;
    zmq::message_t part;
    std::uint64_t bytes = 0;
    bool oversized = false;
    do {
      if (!socket.recv(part, zmq::recv_flags::none)) break;
      bytes += part.size();
      const bool more = part.more();
      if (bytes > WireLimits::kMaxSnapshotBytes) oversized = true;  // drained, not kept
      if (!oversized) reply.emplace_back(std::move(part));
      if (!more) break;
    } while (true);
    if (oversized) {
      error_ = address + ": snapshot larger than " + std::to_string(WireLimits::kMaxSnapshotBytes) + " bytes; ignored";
      return SnapshotStatus::BadReply;
    }
    std::size_t count = 0;
    if (reply.size() < 2 || reply[0].to_string_view() != "SNAPSHOT") {
      error_ = address + ": reply is not [\"SNAPSHOT\", N, ...]" +
               (reply.size() >= 2 && reply[0].to_string_view() == "ERROR" ? ": " + reply[1].to_string() : "");
      return SnapshotStatus::BadReply;
    }
    const auto n = reply[1].to_string_view();
    if (std::from_chars(n.data(), n.data() + n.size(), count).ec != std::errc{} || reply.size() != 2 + 2 * count) {
      error_ = address + ": snapshot announces " + std::string(n.substr(0, 20)) + " entries but carries " +
               std::to_string((reply.size() - 2) / 2);
      return SnapshotStatus::BadReply;
    }
    for (std::size_t i = 0; i < count; ++i) {
      Envelope envelope;
      if (codec_.decode(reply[2 + 2 * i].to_string_view(), reply[3 + 2 * i].to_string_view(), envelope) ==
          DecodeStatus::Ok)
        out.push_back(std::move(envelope));
    }
    return SnapshotStatus::Ok;
  } catch (const zmq::error_t& e) {
    error_ = address + ": " + e.what();
    return SnapshotStatus::Timeout;
  }
}

}  // namespace aspace::stream
