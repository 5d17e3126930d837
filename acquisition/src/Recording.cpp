#include "aspace/acquisition/Recording.h"

#include <cctype>
#include <cmath>

namespace aspace::acquisition {
namespace {

bool sameIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

}  // namespace

int PointQuantities::indexOf(std::string_view label) const {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label) return static_cast<int>(i);
  return -1;
}

const RecordingParameter* Recording::parameter(std::string_view group, std::string_view name) const {
  for (const auto& p : parameters)
    if (sameIgnoringCase(p.group, group) && sameIgnoringCase(p.name, name)) return &p;
  return nullptr;
}

std::optional<double> Recording::number(std::string_view group, std::string_view name) const {
  const RecordingParameter* p = parameter(group, name);
  if (!p || p->numbers.empty() || !std::isfinite(p->numbers.front())) return std::nullopt;
  return p->numbers.front();
}

}  // namespace aspace::acquisition
