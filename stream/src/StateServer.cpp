#include "aspace/stream/StateServer.h"

#include <cerrno>
#include <stdexcept>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/TransportSecurity.h"
#include "aspace/stream/WireLimits.h"

namespace aspace::stream {

StateServer::StateServer(zmq::context_t& context, std::string_view endpoint)
    : socket_(context, zmq::socket_type::router) {
  const std::string address = Endpoint::normalise(endpoint);
  socket_.set(zmq::sockopt::linger, 0);
  socket_.set(zmq::sockopt::sndhwm, 1000);
  socket_.set(zmq::sockopt::rcvhwm, 1000);
  socket_.set(zmq::sockopt::maxmsgsize, WireLimits::kMaxRequestBytes);  // requests are two short frames
  TransportSecurity::prepareBind(socket_, address);
  try {
    socket_.bind(address);
  } catch (const zmq::error_t& e) {
    throw std::runtime_error("cannot bind state endpoint " + address + ": " + e.what());
  }
  endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
}

int StateServer::serve(const StateCache& cache, int timeout_ms) {
  int answered = 0;
  try {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) <= 0) return 0;
    std::vector<zmq::message_t> request;
    for (;;) {
      request.clear();
      zmq::message_t part;
      if (!socket_.recv(part, zmq::recv_flags::dontwait)) break;
      request.push_back(std::move(part));
      while (request.back().more() && request.size() < 16) {
        zmq::message_t next;
        (void)socket_.recv(next, zmq::recv_flags::none);
        request.push_back(std::move(next));
      }
      bool more = request.back().more();
      const bool oversized = more;
      while (more) {  // discard an oversized request's tail
        zmq::message_t next;
        (void)socket_.recv(next, zmq::recv_flags::none);
        more = next.more();
      }
      if (oversized) request.resize(1);  // answered as a bad request
      answer(cache, request);
      ++answered;
    }
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR && e.num() != EHOSTUNREACH) throw;
  }
  return answered;
}

void StateServer::answer(const StateCache& cache, std::vector<zmq::message_t>& request) {
  // request[0] is the ROUTER identity; REQ clients add an empty delimiter.
  std::size_t body = 1;
  const bool delimited = request.size() > 1 && request[1].size() == 0;
  if (delimited) body = 2;
  auto reply = [&](std::vector<std::string_view> frames) {
    socket_.send(zmq::buffer(request[0].data(), request[0].size()), zmq::send_flags::sndmore);
    if (delimited) socket_.send(zmq::const_buffer(nullptr, 0), zmq::send_flags::sndmore);
    for (std::size_t i = 0; i < frames.size(); ++i)
      socket_.send(zmq::const_buffer(frames[i].data(), frames[i].size()),
                   i + 1 < frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
  };
  const std::size_t parts = request.size() - body;
  if (parts < 1 || parts > 2 || request[body].to_string_view() != "SNAPSHOT") {
    ++counters_.bad_requests;
    reply({"ERROR", "expected [\"SNAPSHOT\"] or [\"SNAPSHOT\", session]"});
    return;
  }
  std::string_view session;
  if (parts == 2) {
    session = request[body + 1].to_string_view();
    if (!session.empty() && !Topic::isValidSession(session)) {
      ++counters_.bad_requests;
      reply({"ERROR", "invalid session name in SNAPSHOT request"});
      return;
    }
  }
  scratch_.clear();
  cache.snapshot(session, scratch_);
  const std::string count = std::to_string(scratch_.size());
  std::vector<std::string_view> frames{"SNAPSHOT", count};
  for (const auto& [topic, payload] : scratch_) {
    frames.push_back(topic);
    frames.push_back(payload);
  }
  reply(frames);
  ++counters_.snapshots;
}

}  // namespace aspace::stream
