#pragma once
// aspace::analysis — a marker set: how each joint of the body model is estimated from labelled
// markers. A joint is the weighted mean of named markers; a joint may have several alternative
// definitions (tried in order, per frame), e.g. pelvis from four ASIS/PSIS markers or from
// two ASIS + sacrum. Labels match literally after normalisation first (LabelNormaliser::literal:
// subject prefix, case, separators), then by landmark (LabelNormaliser::canonical: side and
// synonyms, so "LASI" finds "L.ASIS", "L_IAS", "pLeftASI" or "Name:WaistLFront").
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

/// What a recording's labels stand for: markers on the skin, or points of a skeleton a reader
/// computed by forward kinematics (ASF/AMC: each bone's distal end, named after the bone; BVH:
/// each joint's origin, named after the joint). The same name ("LeftUpLeg") is the knee in one
/// and the hip in the other, so a preset says which it reads.
enum class LabelKind { Any, Markers, BoneEnds, JointOrigins };
std::string_view labelKindName(LabelKind kind);

/// A recording's labels prepared for binding: literal and canonical forms, computed once and
/// shared by every preset tried. Labels whose marker never has a valid sample count as absent.
class LabelIndex {
 public:
  explicit LabelIndex(const std::vector<std::string>& labels, const std::vector<std::uint8_t>* present = nullptr);

  struct Match {
    int marker = -1;
    bool literal = false;                 ///< matched by the literal form (false: by landmark)
    std::vector<int> alternatives;        ///< other present markers with the same landmark (synonym matches)
  };
  /// The first present label equal to `wanted` literally, else the first with the same landmark.
  Match find(std::string_view wanted) const;
  const std::vector<std::string>& labels() const { return labels_; }
  int size() const { return static_cast<int>(labels_.size()); }

 private:
  std::vector<std::string> labels_;
  std::vector<std::string> literal_;    // "" when absent
  std::vector<std::string> canonical_;  // "" when absent
};

class MarkerSet {
 public:
  using Definition = std::vector<WeightedMarker>;

  explicit MarkerSet(std::string name = {}, std::string description = {}, LabelKind kind = LabelKind::Markers);

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  LabelKind kind() const { return kind_; }
  /// The distinct approximation notes of the set's definitions (see define()).
  std::vector<std::string> approximations() const;
  /// The note of one alternative ("" for a plain anatomical definition).
  const std::string& note(Joint joint, std::size_t alternative) const {
    return notes_[static_cast<size_t>(index(joint))][alternative];
  }

  /// Adds an alternative definition for `joint` (weights need not sum to 1: they are
  /// normalised; a negative weight extrapolates, e.g. 1.5 thigh - 0.5 shank). Alternatives are
  /// tried in the order added. `note` says what the definition approximates ("knee = midpoint of
  /// the thigh and shank clusters"); a recording whose labels give the alternative is warned.
  MarkerSet& define(Joint joint, Definition markers, std::string note = {});
  /// Shorthand: joint = plain mean of these labels.
  MarkerSet& mean(Joint joint, std::initializer_list<const char*> labels);

  const std::vector<Definition>& definitions(Joint joint) const {
    return definitions_[static_cast<size_t>(index(joint))];
  }
  bool defines(Joint joint) const { return !definitions(joint).empty(); }

  /// Resolves labels to marker indices (see the header comment for how labels match). With
  /// `present` (one flag per label), a label whose marker has no valid sample counts as absent.
  MarkerSetBinding bind(const std::vector<std::string>& labels,
                        const std::vector<std::uint8_t>* present = nullptr) const;
  MarkerSetBinding bind(const LabelIndex& labels) const;
  /// Per label: 1 when the marker has at least one valid sample.
  static std::vector<std::uint8_t> presentMarkers(const MarkerSequence& markers);

  /// "Subj:R.Knee" -> "rknee" (LabelNormaliser::literal).
  static std::string normaliseLabel(std::string_view label);

 private:
  std::string name_;
  std::string description_;
  LabelKind kind_ = LabelKind::Markers;
  std::vector<std::vector<Definition>> definitions_;  // kLandmarkCount entries
  std::vector<std::vector<std::string>> notes_;       // one per definition
};

}  // namespace aspace::analysis
