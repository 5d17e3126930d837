#pragma once
// TransportSecurity: the one rule every socket of the house follows when it binds or connects
// (docs/deploy.md). With a key pair (`--curve-secret`), every bound socket is a CURVE server;
// with a server key (`--curve-server`), every connecting socket is a CURVE client of it. A ZAP
// handler (zguide "Stonehouse": inproc://zeromq.zap.01 on the process's context, a REP socket on
// a thread of its own) admits only the client keys of the allow-list (`--curve-allow`); every
// refusal is counted and logged once per peer address and key. A TCP bind off loopback is refused
// unless CURVE with an allow-list guards it or `--insecure` says otherwise; loopback needs
// nothing, and ipc:// relies on the socket file's permissions.
//
// One instance per process, made right after the context and before any socket: the handler must
// be bound before a CURVE server accepts a peer (libzmq admits everyone when no handler is
// there). Without an instance, the defaults hold (no CURVE; off-loopback binds refused).
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>
#include <zmq.hpp>

#include "aspace/stream/CurveKeys.h"

namespace aspace::stream {

struct CurveSettings {
  std::optional<CurveKeyPair> own;   ///< this process's key pair: bound sockets become CURVE servers
  std::string server_key;            ///< connecting sockets become CURVE clients of this public key
  /// Per publisher: (normalised endpoint, its public key), for a process that reads publishers with
  /// different keys. A key applies to connections to that endpoint and to the state endpoint beside
  /// it (port + 1); server_key (if any) to the others. With such keys and no server_key, connecting
  /// to an endpoint none names is refused (no silent plain connection beside CURVE ones).
  std::vector<std::pair<std::string, std::string>> endpoint_server_keys;
  std::vector<std::string> allowed;  ///< client public keys a CURVE server admits (empty: any key)
  bool insecure = false;             ///< allow TCP binds off loopback without CURVE and an allow-list
  std::ostream* log = nullptr;       ///< where refusals are reported (once per peer); null: quiet
};

class TransportSecurity {
 public:
  /// Installs `settings` for every socket made while this lives; starts the ZAP handler on
  /// `context` when there is a key pair (null: a process that only connects, whose key pair is its
  /// client identity; a bind then refuses CURVE). Throws std::runtime_error when another instance
  /// lives or CURVE is absent.
  TransportSecurity(zmq::context_t* context, CurveSettings settings);
  ~TransportSecurity();
  TransportSecurity(const TransportSecurity&) = delete;
  TransportSecurity& operator=(const TransportSecurity&) = delete;

  /// Sets CURVE server options on a socket about to bind `address` (normalised); throws
  /// std::runtime_error naming the address when the bind would be off loopback unguarded.
  static void prepareBind(zmq::socket_t& socket, const std::string& address);
  /// Sets CURVE client options on a socket about to connect to `address` (normalised; empty: not
  /// known yet, the default key only). With no server key for it: nothing. Throws
  /// std::runtime_error naming the address when per-endpoint keys are set and none is its.
  static void prepareConnect(zmq::socket_t& socket, std::string_view address = {});
  /// Whether a normalised address stays on this host (tcp:// to 127.x, ::1, localhost; ipc, inproc).
  static bool isLocal(const std::string& address);
  /// CURVE handshakes the ZAP handler refused (client key not allowed), since start (any thread).
  static std::uint64_t refused();
  /// CURVE handshakes the ZAP handler admitted, since start.
  static std::uint64_t admitted();
  /// Whether bound sockets are CURVE servers now.
  static bool serving();

 private:
  void run(zmq::socket_t handler);
  void refuse(const std::string& address, const std::string& key);
  CurveSettings settings_;
  std::unordered_set<std::string> allowed_;
  std::set<std::pair<std::string, std::string>> reported_;  // (address, key) already logged
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace aspace::stream
