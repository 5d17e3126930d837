#include "aspace/acquisition/GaitEvents.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace aspace::acquisition {

namespace {
std::string lower(std::string s) {
  std::string out;
  for (char c : s)
    if (c != '\0') out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}
}  // namespace

std::vector<double> footStrikeTimes(const Recording& r, bool right) {
  std::vector<double> t;
  const std::string side = right ? "right" : "left";
  const std::string header_label = right ? "rhs" : "lhs";
  for (const auto& e : r.events) {
    const std::string label = lower(e.label), context = lower(e.context);
    // Motion Analysis files store "RHS" in the context with an empty label; header events in the label.
    if ((label == "foot strike" && context == side) || (label == header_label && context.empty()) ||
        (context == header_label && label.empty()))
      t.push_back(e.time_s);
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end(), [](double a, double b) { return std::abs(a - b) < 1e-3; }), t.end());
  return t;
}

}  // namespace aspace::acquisition
