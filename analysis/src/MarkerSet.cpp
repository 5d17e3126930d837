#include "aspace/analysis/MarkerSet.h"

#include <algorithm>

#include "aspace/analysis/LabelNormaliser.h"

namespace aspace::analysis {

std::string_view labelKindName(LabelKind kind) {
  switch (kind) {
    case LabelKind::Markers: return "markers";
    case LabelKind::BoneEnds: return "bone-ends";
    case LabelKind::JointOrigins: return "joint-origins";
    case LabelKind::Any: break;
  }
  return "any";
}

LabelIndex::LabelIndex(const std::vector<std::string>& labels, const std::vector<std::uint8_t>* present)
    : labels_(labels) {
  literal_.reserve(labels.size());
  canonical_.reserve(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    const bool absent = present && i < present->size() && !(*present)[i];
    literal_.push_back(absent ? std::string() : LabelNormaliser::literal(labels[i]));
    canonical_.push_back(absent || literal_.back().empty() ? std::string() : LabelNormaliser::canonical(labels[i]));
  }
}

LabelIndex::Match LabelIndex::find(std::string_view wanted) const {
  Match m;
  const std::string key = LabelNormaliser::literal(wanted);
  if (key.empty()) return m;
  for (size_t i = 0; i < literal_.size(); ++i)
    if (literal_[i] == key) {
      m.marker = static_cast<int>(i);
      m.literal = true;
      return m;
    }
  const std::string ckey = LabelNormaliser::canonical(wanted);
  for (size_t i = 0; i < canonical_.size(); ++i) {
    if (canonical_[i] != ckey) continue;
    if (m.marker < 0) {
      m.marker = static_cast<int>(i);
    } else if (literal_[i] != literal_[static_cast<size_t>(m.marker)]) {
      m.alternatives.push_back(static_cast<int>(i));
    }
  }
  return m;
}

MarkerSet::MarkerSet(std::string name, std::string description, LabelKind kind)
    : name_(std::move(name)), description_(std::move(description)), kind_(kind), definitions_(kLandmarkCount),
      notes_(kLandmarkCount) {}

MarkerSet& MarkerSet::define(Joint joint, Definition markers, std::string note) {
  definitions_[static_cast<size_t>(index(joint))].push_back(std::move(markers));
  notes_[static_cast<size_t>(index(joint))].push_back(std::move(note));
  return *this;
}

std::vector<std::string> MarkerSet::approximations() const {
  std::vector<std::string> out;
  for (const auto& joint : notes_)
    for (const auto& n : joint)
      if (!n.empty() && std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

MarkerSet& MarkerSet::mean(Joint joint, std::initializer_list<const char*> labels) {
  Definition d;
  for (const char* l : labels) d.push_back({l, 1.0});
  return define(joint, std::move(d));
}

std::string MarkerSet::normaliseLabel(std::string_view label) { return LabelNormaliser::literal(label); }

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

MarkerSetBinding MarkerSet::bind(const std::vector<std::string>& labels, const std::vector<std::uint8_t>* present) const {
  return bind(LabelIndex(labels, present));
}

MarkerSetBinding MarkerSet::bind(const LabelIndex& index) const {
  const auto& labels = index.labels();
  std::array<std::vector<MarkerSetBinding::Alternative>, kLandmarkCount> joints;
  int synonym_terms = 0;
  std::vector<std::string> notes;
  auto note = [&](std::string n) {
    if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(std::move(n));
  };
  for (int j = 0; j < kLandmarkCount; ++j) {
    for (std::size_t a = 0; a < definitions_[static_cast<size_t>(j)].size(); ++a) {
      const Definition& def = definitions_[static_cast<size_t>(j)][a];
      MarkerSetBinding::Alternative alt;
      double total = 0.0;
      bool complete = !def.empty();
      int synonyms = 0;
      std::vector<std::string> ambiguous;
      for (const WeightedMarker& m : def) {
        const LabelIndex::Match found = index.find(m.label);
        if (found.marker < 0) {
          complete = false;
          break;
        }
        if (!found.literal) ++synonyms;
        for (int other : found.alternatives) {
          const LabelParts p = LabelNormaliser::parse(labels[static_cast<size_t>(found.marker)]);
          const std::string_view words = LabelNormaliser::describe(p.landmark);
          ambiguous.push_back("labels '" + labels[static_cast<size_t>(found.marker)] + "' and '" +
                              labels[static_cast<size_t>(other)] + "' both read as " +
                              (p.side == 'L' ? "left " : p.side == 'R' ? "right " : "") +
                              std::string(words.empty() ? p.body : words) + "; '" +
                              labels[static_cast<size_t>(found.marker)] + "' used for " +
                              std::string(jointName(j)));
        }
        alt.push_back({found.marker, m.weight});
        total += m.weight;
      }
      if (!complete || total == 0.0) continue;
      for (auto& t : alt) t.weight /= total;
      // The labels give an approximate definition: it may be used, so it is said.
      if (const std::string& n = notes_[static_cast<size_t>(j)][a]; !n.empty()) note(name_ + ": " + n);
      // Only what the binding will use first counts towards the score and the warnings.
      if (joints[static_cast<size_t>(j)].empty()) {
        synonym_terms += synonyms;
        for (auto& a : ambiguous) note(std::move(a));
      }
      joints[static_cast<size_t>(j)].push_back(std::move(alt));
    }
  }
  // One marker standing alone for two joints (e.g. a synonym that reads the same label for both
  // sides) makes a degenerate limb: say which.
  for (int a = 0; a < kLandmarkCount; ++a)
    for (int b = a + 1; b < kLandmarkCount; ++b) {
      const auto& ja = joints[static_cast<size_t>(a)];
      const auto& jb = joints[static_cast<size_t>(b)];
      if (ja.empty() || jb.empty() || ja[0].size() != 1 || jb[0].size() != 1 || ja[0][0].marker != jb[0][0].marker)
        continue;
      note("label '" + labels[static_cast<size_t>(ja[0][0].marker)] + "' is the only marker of both " +
           std::string(jointName(a)) + " and " + std::string(jointName(b)));
    }
  MarkerSetBinding binding(name_, std::move(joints), index.size());
  binding.setMatchReport(synonym_terms, std::move(notes));
  return binding;
}

}  // namespace aspace::analysis
