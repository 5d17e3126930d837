// The `aspace` executable: every registered subcommand, one exit-status rule (cli/Command.h).
#include <algorithm>
#include <iostream>
#include <map>

#include "Command.h"
#include "aspace/monitor/HttpAddress.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/Topic.h"

namespace aspace::cli {

std::vector<CommandEntry>& commandRegistry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool registerCommand(CommandEntry entry) {
  commandRegistry().push_back(std::move(entry));
  return true;
}

namespace {
// A CLI11 check that runs `parse` on the value: its std::invalid_argument is the usage error.
CLI::Validator parseCheck(void (*parse)(const std::string&), std::string name) {
  return CLI::Validator(
      [parse](std::string& text) -> std::string {
        try {
          parse(text);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      std::move(name));
}
}  // namespace

CLI::Validator endpointCheck() {
  return parseCheck([](const std::string& t) { (void)stream::Endpoint::normalise(t); }, "ENDPOINT");
}

CLI::Validator httpAddressCheck() {
  return parseCheck([](const std::string& t) { (void)monitor::HttpAddress::parse(t); }, "ADDR:PORT");
}

CLI::Validator sessionCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (stream::Topic::isValidSession(text)) return {};
        return "session '" + text + "': expected 1-64 characters of A-Z a-z 0-9 . _ -";
      },
      "SESSION");
}

}  // namespace aspace::cli

namespace {

constexpr int kUsageError = 2;

std::string commandList() {
  std::string list;
  for (const auto& entry : aspace::cli::commandRegistry()) list += (list.empty() ? "" : ", ") + entry.name;
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aspace::cli;
  CLI::App app{"aspace: real-time gait analysis with action spaces (aSpaces)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "aspace 0.1.0");
  auto& registry = commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> runs;
  for (auto& entry : registry) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.description);
    runs[sub] = entry.configure(*sub);
  }
  // CLI11 would answer an unknown command with "A subcommand is required": name it instead.
  if (argc < 2) {
    std::cerr << "error: no command given; expected one of " << commandList() << " (aspace --help)\n";
    return kUsageError;
  }
  const std::string first = argv[1];
  if (!first.starts_with("-") &&
      std::none_of(registry.begin(), registry.end(), [&](const CommandEntry& e) { return e.name == first; })) {
    std::cerr << "error: unknown command '" << first << "'; expected one of " << commandList() << "\n";
    return kUsageError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << "error: " << e.what() << " (aspace " << (first.starts_with("-") ? "" : first + " ") << "--help)\n";
    return kUsageError;
  }
  for (auto& [sub, run] : runs) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const UsageError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kUsageError;
      } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  return kUsageError;
}
