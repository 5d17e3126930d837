#pragma once
// The transport-security options every command that binds or connects TCP shares (docs/deploy.md):
// --curve-secret FILE, --curve-server KEY|FILE, --curve-allow FILE, --insecure. applyCurveOptions()
// reads the key files and installs stream::TransportSecurity on the command's context; call it
// right after making the context, before any socket.
#include <CLI/CLI.hpp>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "aspace/stream/TransportSecurity.h"

namespace aspace::cli {

struct CurveOptions {
  std::string secret_file;  ///< this process's key pair (aspace keygen's NAME.key)
  /// The public key (or .pub file) of the publishers this one connects to; or, per publisher,
  /// ENDPOINT=KEY|FILE (repeatable: a process reading publishers with different keys).
  std::vector<std::string> server_keys;
  std::string allow_file;   ///< client public keys admitted by this process's bound sockets
  bool insecure = false;    ///< bind off loopback without CURVE
};

/// Adds the options to `sub`. `binds` / `connects`: which of them the command can use.
void addCurveOptions(CLI::App& sub, CurveOptions& options, bool binds, bool connects);
/// Reads the files and installs the settings (errors: "FILE: reason", exit status 1). `context`:
/// the one the command's sockets use (null for a command that only connects, as the monitor).
std::unique_ptr<stream::TransportSecurity> applyCurveOptions(zmq::context_t* context, const CurveOptions& options,
                                                             std::ostream* log);

}  // namespace aspace::cli
