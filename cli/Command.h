#pragma once
// The command layer: parses options, wires the modules, prints. Nothing depends on it.
// Each subcommand lives in its own cli/<Name>Command.cpp and registers itself with
// ASPACE_REGISTER_COMMAND, so adding a command touches no shared file.
//
// Exit status (README, "Exit status"): 0 done; 1 a runtime error (a file, device, socket or model
// that cannot be used), printed as "error: FILE: reason"; 2 a usage error (an unknown command or
// option, a malformed or contradictory option value), printed as "error: reason". `listen` adds 3
// (--count not reached before --timeout).
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace aspace::cli {

/// The command line itself is wrong (exit status 2), whatever the files say.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// CLI11 check for an endpoint option: a port in 1-65535, tcp://HOST:PORT, ipc://PATH or
/// inproc://NAME (stream::Endpoint's rules), refused at parse time.
CLI::Validator endpointCheck();
/// CLI11 check for the monitor's --http: PORT, :PORT or HOST:PORT, port 0-65535 (0: any free port).
CLI::Validator httpAddressCheck();
/// CLI11 check for a session name: 1-64 characters of A-Z a-z 0-9 . _ -.
CLI::Validator sessionCheck();

/// Adds a subcommand's options to `sub` and returns the function that runs it (exit status).
using CommandConfigure = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandEntry {
  std::string name;
  std::string description;
  CommandConfigure configure;
};

std::vector<CommandEntry>& commandRegistry();
bool registerCommand(CommandEntry entry);

}  // namespace aspace::cli

#define ASPACE_REGISTER_COMMAND(ident, name, description, configure) \
  static const bool ident##_registered = ::aspace::cli::registerCommand({name, description, configure})
