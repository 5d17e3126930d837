#pragma once
// The last JSON object a command printed on stderr: `listen --json` and `online` end with a stats
// line there, which the process tests read.
#include <nlohmann/json.hpp>

#include "ChildProcess.h"

namespace aspace::test {

inline nlohmann::json lastStatsLine(const ChildProcess& process) {
  const auto all = lines(process.err());
  for (auto it = all.rbegin(); it != all.rend(); ++it)
    if (it->starts_with("{")) return nlohmann::json::parse(*it);
  return nlohmann::json();
}

}  // namespace aspace::test
