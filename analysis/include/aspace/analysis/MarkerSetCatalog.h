#pragma once
// aspace::analysis — the marker-set presets (marker protocols of the labs in our data and of common
// tools; skeleton bone maps for ASF/AMC and BVH rigs), and the choice of a preset from a
// recording's labels: every preset is scored, the one resolving most joints wins, and the ranking
// says why (MarkerSetScore: joints each preset resolves and the labels it used).
#include <string>
#include <string_view>
#include <vector>

#include "aspace/analysis/MarkerSet.h"

namespace aspace::analysis {

/// Result of choosing a marker set for a list of labels.
struct MarkerSetChoice {
  const MarkerSet* set = nullptr;  ///< nullptr when no preset resolves the pelvis
  MarkerSetBinding binding;
  int resolved = 0;                ///< body-model joints resolved
};

/// One preset scored on one recording's labels.
struct MarkerSetScore {
  const MarkerSet* set = nullptr;
  MarkerSetBinding binding;
  int resolved = 0;       ///< body-model joints resolved (0..15)
  int unresolved = 0;     ///< joints the set defines but the labels cannot give
  bool eligible = false;  ///< may be chosen: reads this kind of labels and resolves the pelvis
  std::string why_not;    ///< when not eligible
};

class MarkerSetCatalog {
 public:
  /// All presets, in catalogue order (the order breaks ties): plug-in-gait, plug-in-gait-lower,
  /// helen-hayes, qualisys, xsens, opensim-gait2354, opensim-fullbody, opensim-joint-centres,
  /// descriptive, cmu-asf, cmu-bvh, motive, anatomical, clusters, mobu-asf, mobu-bvh, biped-bvh.
  static const std::vector<MarkerSet>& presets();
  /// Preset by name, or nullptr.
  static const MarkerSet* find(std::string_view name);
  /// "plug-in-gait, plug-in-gait-lower, ..." for messages.
  static std::string names();

  /// Every preset scored on `labels`, best first: eligible before not, then most joints
  /// resolved, fewest labels matched by landmark rather than literally (a lab's own preset before
  /// one that reads its labels through synonyms: a lower-body Qualisys file gets qualisys, not
  /// plug-in-gait-lower), fewest defined-but-unresolved joints (a lower-body file gets
  /// plug-in-gait-lower, not plug-in-gait), catalogue order. Presets for another kind of labels than
  /// `kind` are not eligible (unless kind is Any).
  static std::vector<MarkerSetScore> rank(const LabelIndex& labels, LabelKind kind = LabelKind::Any);
  /// The best eligible preset of rank(), or set == nullptr.
  static MarkerSetChoice choose(const std::vector<std::string>& labels,
                                const std::vector<std::uint8_t>* present = nullptr, LabelKind kind = LabelKind::Any);
  /// As above, ignoring markers that have no valid sample in `markers`.
  static MarkerSetChoice choose(const MarkerSequence& markers, LabelKind kind = LabelKind::Any);
  /// Binds a given set (preset or user-defined).
  static MarkerSetChoice use(const MarkerSet& set, const std::vector<std::string>& labels,
                             const std::vector<std::uint8_t>* present = nullptr);
  static MarkerSetChoice use(const MarkerSet& set, const MarkerSequence& markers);
  /// Scores one set on labels (as rank() does for presets).
  static MarkerSetScore score(const MarkerSet& set, const LabelIndex& labels, LabelKind kind = LabelKind::Any);
};

}  // namespace aspace::analysis
