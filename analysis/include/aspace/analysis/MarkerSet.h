#pragma once
// aspace::analysis — a marker set: how each joint of the body model is estimated from labelled
// markers. A joint is the weighted mean of named markers; a joint may have several alternative
// definitions (tried in order, per frame), e.g. pelvis from four ASIS/PSIS markers or from
// two ASIS + sacrum. Labels match after normalisation (see normaliseLabel).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/analysis/Joint.h"
#include "aspace/analysis/MarkerSequence.h"
#include "aspace/analysis/MarkerSetBinding.h"

namespace aspace::analysis {

struct WeightedMarker {
  std::string label;
  double weight = 1.0;
};

class MarkerSet {
 public:
  using Definition = std::vector<WeightedMarker>;

  explicit MarkerSet(std::string name = {}, std::string description = {});

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }

  /// Adds an alternative definition for `joint` (weights need not sum to 1: they are
  /// normalised). Alternatives are tried in the order added.
  MarkerSet& define(Joint joint, Definition markers);
  /// Shorthand: joint = plain mean of these labels.
  MarkerSet& mean(Joint joint, std::initializer_list<const char*> labels);

  const std::vector<Definition>& definitions(Joint joint) const {
    return definitions_[static_cast<size_t>(index(joint))];
  }
  bool defines(Joint joint) const { return !definitions(joint).empty(); }

  /// Resolves labels to marker indices. Subject prefixes ("Subj:LASI"), case, and the
  /// separators ' ', '.', '_', '-' are ignored; the first matching label wins. With `present`
  /// (one flag per label), a label whose marker has no valid sample counts as absent.
  MarkerSetBinding bind(const std::vector<std::string>& labels,
                        const std::vector<std::uint8_t>* present = nullptr) const;
  /// Per label: 1 when the marker has at least one valid sample.
  static std::vector<std::uint8_t> presentMarkers(const MarkerSequence& markers);

  /// "Subj:R.Knee" -> "rknee".
  static std::string normaliseLabel(std::string_view label);

 private:
  std::string name_;
  std::string description_;
  std::vector<std::vector<Definition>> definitions_;  // kLandmarkCount entries
};

}  // namespace aspace::analysis
