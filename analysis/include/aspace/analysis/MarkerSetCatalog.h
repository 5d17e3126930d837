#pragma once
// aspace::analysis — the marker-set presets for the labs in our data, and the automatic choice of
// a preset from a recording's labels (the one that resolves most joints).
#include <string>
#include <string_view>
#include <vector>

#include "aspace/analysis/MarkerSet.h"

namespace aspace::analysis {

/// Result of choosing a marker set for a list of labels.
struct MarkerSetChoice {
  const MarkerSet* set = nullptr;  ///< nullptr when no preset resolves any joint
  MarkerSetBinding binding;
  int resolved = 0;                ///< body-model joints resolved
};

class MarkerSetCatalog {
 public:
  /// All presets: plug-in-gait, plug-in-gait-lower, helen-hayes, qualisys, xsens, opensim-gait2354,
  /// opensim-fullbody, opensim-joint-centres, descriptive, cmu-asf, cmu-bvh.
  static const std::vector<MarkerSet>& presets();
  /// Preset by name, or nullptr.
  static const MarkerSet* find(std::string_view name);
  /// The preset resolving most joints (ties: fewer defined-but-unresolved joints, then catalogue
  /// order). A preset must resolve at least the pelvis to be chosen.
  static MarkerSetChoice choose(const std::vector<std::string>& labels,
                                const std::vector<std::uint8_t>* present = nullptr);
  /// As above, ignoring markers that have no valid sample in `markers`.
  static MarkerSetChoice choose(const MarkerSequence& markers);
  /// Binds a given set (preset or user-defined).
  static MarkerSetChoice use(const MarkerSet& set, const std::vector<std::string>& labels,
                             const std::vector<std::uint8_t>* present = nullptr);
  static MarkerSetChoice use(const MarkerSet& set, const MarkerSequence& markers);
};

}  // namespace aspace::analysis
