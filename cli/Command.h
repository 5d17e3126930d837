#pragma once
// The command layer: parses options, wires the modules, prints. Nothing depends on it.
// Each subcommand lives in its own cli/<Name>Command.cpp and registers itself with
// ASPACE_REGISTER_COMMAND, so adding a command touches no shared file.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace aspace::cli {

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
