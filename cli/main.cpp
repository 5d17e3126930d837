#include <algorithm>
#include <iostream>
#include <map>

#include "Command.h"

namespace aspace::cli {

std::vector<CommandEntry>& commandRegistry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool registerCommand(CommandEntry entry) {
  commandRegistry().push_back(std::move(entry));
  return true;
}

}  // namespace aspace::cli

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (auto& [sub, run] : runs) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  return 2;
}
