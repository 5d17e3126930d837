#include "CurveOptions.h"

#include "Command.h"
#include "aspace/stream/Endpoint.h"

namespace aspace::cli {

void addCurveOptions(CLI::App& sub, CurveOptions& o, bool binds, bool connects) {
  sub.add_option("--curve-secret", o.secret_file,
                 binds ? "CURVE key pair (aspace keygen's NAME.key, mode 0600): every bound socket is a CURVE server"
                       : "CURVE key pair of this client (aspace keygen's NAME.key), for the server's allow-list");
  if (connects)
    sub.add_option("--curve-server", o.server_keys,
                   "Public key of the publishers this connects to (40 Z85 characters, or a .pub file): CURVE client; "
                   "repeat as ENDPOINT=KEY|FILE for publishers with keys of their own")
        ->allow_extra_args(false);  // one value an occurrence: a positional after it stays positional
  if (binds) {
    sub.add_option("--curve-allow", o.allow_file,
                   "Client public keys admitted (one a line, or concatenated .pub files); others are refused and counted");
    sub.add_flag("--insecure", o.insecure, "Allow binding TCP off loopback without CURVE and an allow-list");
  }
}

std::unique_ptr<stream::TransportSecurity> applyCurveOptions(zmq::context_t* context, const CurveOptions& o,
                                                             std::ostream* log) {
  stream::CurveSettings s;
  if (!o.secret_file.empty()) s.own = stream::CurveKeys::readSecret(o.secret_file);
  for (const auto& given : o.server_keys) {
    // ENDPOINT=KEY: an endpoint has a scheme and no '='; a bare key or file name is the default.
    const auto eq = given.find('=');
    const bool per_endpoint = !stream::CurveKeys::isKey(given) && eq != std::string::npos &&
                              given.find("://") != std::string::npos && given.find("://") < eq;
    if (per_endpoint) {
      s.endpoint_server_keys.emplace_back(stream::Endpoint::normalise(given.substr(0, eq)),
                                          stream::CurveKeys::readPublic(given.substr(eq + 1)));
    } else if (s.server_key.empty()) {
      s.server_key = stream::CurveKeys::readPublic(given);
    } else {
      throw UsageError("--curve-server given two default keys ('" + given +
                       "'); give one, and ENDPOINT=KEY for publishers with keys of their own");
    }
  }
  if (!o.allow_file.empty()) {
    if (o.secret_file.empty()) throw UsageError("--curve-allow needs --curve-secret (the server's own key pair)");
    s.allowed = stream::CurveKeys::readAllowList(o.allow_file);
  }
  s.insecure = o.insecure;
  s.log = log;
  return std::make_unique<stream::TransportSecurity>(context, std::move(s));
}

}  // namespace aspace::cli
