#include "aspace/stream/TransportSecurity.h"

#include <zmq.h>

#include <array>
#include <ostream>
#include <stdexcept>

#include "aspace/stream/Endpoint.h"

namespace aspace::stream {

namespace {
constexpr std::int64_t kCurveHandshakeBytes = 1024;
std::atomic<TransportSecurity*> g_active{nullptr};
std::atomic<std::uint64_t> g_refused{0};
std::atomic<std::uint64_t> g_admitted{0};
// The settings the static members read; written only while no socket of the house exists yet.
const CurveSettings* g_settings = nullptr;
}  // namespace

TransportSecurity::TransportSecurity(zmq::context_t* context, CurveSettings settings) : settings_(std::move(settings)) {
  TransportSecurity* expected = nullptr;
  if (!g_active.compare_exchange_strong(expected, this))
    throw std::runtime_error("TransportSecurity: one instance per process");
  if ((settings_.own || !settings_.server_key.empty() || !settings_.endpoint_server_keys.empty()) && !zmq_has("curve")) {
    g_active = nullptr;
    throw std::runtime_error("this libzmq has no CURVE (zmq_has(\"curve\") is 0): it needs libsodium");
  }
  allowed_.insert(settings_.allowed.begin(), settings_.allowed.end());
  g_settings = &settings_;
  if (settings_.own && context) {
    zmq::socket_t handler(*context, zmq::socket_type::rep);
    handler.set(zmq::sockopt::linger, 0);
    try {
      handler.bind("inproc://zeromq.zap.01");  // the address libzmq asks (RFC 27)
    } catch (const zmq::error_t& e) {
      g_active = nullptr;
      g_settings = nullptr;
      throw std::runtime_error(std::string("cannot bind the ZAP handler: ") + e.what());
    }
    thread_ = std::thread(&TransportSecurity::run, this, std::move(handler));
  }
}

TransportSecurity::~TransportSecurity() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  g_settings = nullptr;
  g_active = nullptr;
}

std::uint64_t TransportSecurity::refused() { return g_refused.load(std::memory_order_relaxed); }
std::uint64_t TransportSecurity::admitted() { return g_admitted.load(std::memory_order_relaxed); }
bool TransportSecurity::serving() { return g_settings && g_settings->own; }

bool TransportSecurity::isLocal(const std::string& address) {
  if (!address.starts_with("tcp://")) return true;  // ipc:// (file permissions), inproc://
  std::string host = address.substr(6, address.rfind(':') - 6);
  if (const auto semicolon = host.find(';'); semicolon != std::string::npos) host = host.substr(semicolon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  return host.starts_with("127.") || host == "localhost" || host == "::1" || host == "lo";
}

void TransportSecurity::prepareBind(zmq::socket_t& socket, const std::string& address) {
  const CurveSettings* s = g_settings;
  const bool curve = s && s->own;
  if (!isLocal(address) && !(s && s->insecure)) {
    if (!curve)
      throw std::runtime_error("refusing to bind " + address +
                               " off loopback without CURVE: anyone on the network could read every session (give "
                               "--curve-secret FILE and --curve-allow FILE, or --insecure; docs/deploy.md)");
    if (s->allowed.empty())
      throw std::runtime_error("refusing to bind " + address +
                               " off loopback with CURVE but no --curve-allow: any client that has this server's "
                               "public key would be admitted (give --curve-allow FILE, or --insecure)");
  }
  if (!curve) return;
  if (!g_active.load()->thread_.joinable())  // libzmq would admit every client without a handler
    throw std::runtime_error("cannot bind " + address + " as a CURVE server: no ZAP handler in this process");
  // ZMQ_MAXMSGSIZE bounds the handshake's commands too: a CURVE INITIATE (~250 B and the client's
  // metadata) would not pass a publisher's 256-byte subscription limit. 1 KiB passes it and still
  // bounds a subscription (PeerGuard bounds what a peer sends in all).
  if (const auto limit = socket.get(zmq::sockopt::maxmsgsize); limit >= 0 && limit < kCurveHandshakeBytes)
    socket.set(zmq::sockopt::maxmsgsize, kCurveHandshakeBytes);
  socket.set(zmq::sockopt::curve_server, 1);
  socket.set(zmq::sockopt::curve_secretkey, s->own->secret_key);
  socket.set(zmq::sockopt::zap_domain, "aspace");
}

void TransportSecurity::prepareConnect(zmq::socket_t& socket, std::string_view address) {
  const CurveSettings* s = g_settings;
  if (!s) return;
  const std::string* server_key = s->server_key.empty() ? nullptr : &s->server_key;
  if (!address.empty() && !s->endpoint_server_keys.empty()) {
    bool named = false;
    for (const auto& [endpoint, key] : s->endpoint_server_keys)
      if (endpoint == address || (endpoint.starts_with("tcp://") && Endpoint::withPortOffset(endpoint, 1) == address)) {
        server_key = &key;
        named = true;
        break;
      }
    if (!named && !server_key)
      throw std::runtime_error("no CURVE server key for " + std::string(address) +
                               " (give --curve-server " + std::string(address) + "=KEY, or a key for every publisher)");
  }
  if (!server_key) return;
  // Without a key pair of its own a client is still encrypted, with a key made for this socket;
  // an allow-list refuses it.
  const CurveKeyPair pair = s->own ? *s->own : CurveKeys::generate();
  socket.set(zmq::sockopt::curve_serverkey, *server_key);  // read by libzmq at each connect
  socket.set(zmq::sockopt::curve_publickey, pair.public_key);
  socket.set(zmq::sockopt::curve_secretkey, pair.secret_key);
}

void TransportSecurity::refuse(const std::string& address, const std::string& key) {
  g_refused.fetch_add(1, std::memory_order_relaxed);
  // Once per peer: a refused client reconnects every 100 ms, and each attempt is counted, not told.
  // At most kMaxReported peers are remembered: a flood of made-up keys must not grow this set.
  constexpr std::size_t kMaxReported = 1024;
  if (!settings_.log || reported_.size() > kMaxReported) return;
  if (reported_.size() == kMaxReported) {
    reported_.emplace("", "");
    *settings_.log << "curve: " << kMaxReported << " refused peers reported; further ones are counted only\n";
    return;
  }
  if (reported_.emplace(address, key).second)
    *settings_.log << "curve: refused client key " << key << " from " << address
                   << " (not in the allow-list); its further attempts are counted, not logged\n";
}

void TransportSecurity::run(zmq::socket_t handler) {
  zmq::pollitem_t item{handler.handle(), 0, ZMQ_POLLIN, 0};
  std::vector<zmq::message_t> request;
  while (!stop_.load()) {
    try {
      if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) <= 0) continue;
      request.clear();
      do {
        zmq::message_t part;
        if (!handler.recv(part, zmq::recv_flags::dontwait)) break;
        request.push_back(std::move(part));
      } while (request.back().more());
      // [version, request_id, domain, address, identity, mechanism, credentials...] (RFC 27)
      if (request.size() < 6) continue;  // not a ZAP request: libzmq never sends one
      const std::string address = request[3].to_string();
      const std::string mechanism = request[5].to_string();
      std::string key;
      bool ok = false;
      if (mechanism == "CURVE" && request.size() >= 7 && request[6].size() == 32) {
        std::array<char, 41> z85{};
        zmq_z85_encode(z85.data(), static_cast<const std::uint8_t*>(request[6].data()), 32);
        key = z85.data();
        ok = allowed_.empty() || allowed_.contains(key);
      }
      if (ok) g_admitted.fetch_add(1, std::memory_order_relaxed);
      else refuse(address, key.empty() ? mechanism : key);
      const std::string status = ok ? "200" : "400";
      handler.send(zmq::str_buffer("1.0"), zmq::send_flags::sndmore);
      handler.send(request[1], zmq::send_flags::sndmore);
      handler.send(zmq::buffer(status), zmq::send_flags::sndmore);
      handler.send(zmq::buffer(std::string(ok ? "OK" : "client key not allowed")), zmq::send_flags::sndmore);
      handler.send(zmq::buffer(key), zmq::send_flags::sndmore);  // user id: the client's key
      handler.send(zmq::const_buffer(nullptr, 0), zmq::send_flags::none);
    } catch (const zmq::error_t&) {
      // EINTR: look at stop_ and go round.
    }
  }
}

}  // namespace aspace::stream
