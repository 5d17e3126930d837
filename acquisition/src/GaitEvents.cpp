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

// Events of one side and kind: the C3D label ("foot strike", "foot off") with context Left/Right, or
// the Motion Analysis code (e.g. "rhs") as the label with no context or as the context with no label.
std::vector<double> sideEvents(const Recording& r, const std::string& label_wanted, const std::string& code) {
  std::vector<double> t;
  for (const auto& e : r.events) {
    const std::string label = lower(e.label), context = lower(e.context);
    if ((label == label_wanted && (context == "right" || context == "left") && context[0] == code[0]) ||
        (label == code && context.empty()) || (context == code && label.empty()))
      t.push_back(e.time_s);
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end(), [](double a, double b) { return std::abs(a - b) < 1e-3; }), t.end());
  return t;
}
}  // namespace

std::vector<double> footStrikeTimes(const Recording& r, bool right) {
  return sideEvents(r, "foot strike", right ? "rhs" : "lhs");
}

std::vector<double> footOffTimes(const Recording& r, bool right) {
  return sideEvents(r, "foot off", right ? "rto" : "lto");
}

}  // namespace aspace::acquisition
