#include "aspace/analysis/MarkerSet.h"

#include <cctype>

namespace aspace::analysis {

MarkerSet::MarkerSet(std::string name, std::string description)
    : name_(std::move(name)), description_(std::move(description)), definitions_(kLandmarkCount) {}

MarkerSet& MarkerSet::define(Joint joint, Definition markers) {
  definitions_[static_cast<size_t>(index(joint))].push_back(std::move(markers));
  return *this;
}

MarkerSet& MarkerSet::mean(Joint joint, std::initializer_list<const char*> labels) {
  Definition d;
  for (const char* l : labels) d.push_back({l, 1.0});
  return define(joint, std::move(d));
}

std::string MarkerSet::normaliseLabel(std::string_view label) {
  const size_t colon = label.rfind(':');
  if (colon != std::string_view::npos) label.remove_prefix(colon + 1);
  std::string out;
  out.reserve(label.size());
  for (char c : label) {
    if (c == ' ' || c == '.' || c == '_' || c == '-' || c == '\0') continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::vector<std::uint8_t> MarkerSet::presentMarkers(const MarkerSequence& markers) {
  std::vector<std::uint8_t> present(static_cast<size_t>(markers.markerCount()), 0);
  for (int m = 0; m < markers.markerCount(); ++m)
    for (int f = 0; f < markers.frameCount(); ++f)
      if (!markers.isMissing(f, m)) {
        present[static_cast<size_t>(m)] = 1;
        break;
      }
  return present;
}

MarkerSetBinding MarkerSet::bind(const std::vector<std::string>& labels,
                                 const std::vector<std::uint8_t>* present) const {
  std::vector<std::string> normalised;
  normalised.reserve(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    const bool absent = present && i < present->size() && !(*present)[i];
    normalised.push_back(absent ? std::string() : normaliseLabel(labels[i]));
  }
  auto find = [&](const std::string& wanted) {
    const std::string key = normaliseLabel(wanted);
    for (size_t i = 0; i < normalised.size(); ++i)
      if (!key.empty() && normalised[i] == key) return static_cast<int>(i);
    return -1;
  };
  std::array<std::vector<MarkerSetBinding::Alternative>, kLandmarkCount> joints;
  for (int j = 0; j < kLandmarkCount; ++j) {
    for (const Definition& def : definitions_[static_cast<size_t>(j)]) {
      MarkerSetBinding::Alternative alt;
      double total = 0.0;
      bool complete = !def.empty();
      for (const WeightedMarker& m : def) {
        const int idx = find(m.label);
        if (idx < 0) {
          complete = false;
          break;
        }
        alt.push_back({idx, m.weight});
        total += m.weight;
      }
      if (!complete || total == 0.0) continue;
      for (auto& t : alt) t.weight /= total;
      joints[static_cast<size_t>(j)].push_back(std::move(alt));
    }
  }
  return MarkerSetBinding(name_, std::move(joints), static_cast<int>(labels.size()));
}

}  // namespace aspace::analysis
