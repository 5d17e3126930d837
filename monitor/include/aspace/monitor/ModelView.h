#pragma once
// ModelView: what the page needs of the action model, as JSON: key-frames (phase on the mean
// manifold, gait-cycle percent, first aSpace coordinates), the mean manifold in the first three
// aSpace coordinates (the paper's Fig. 7 background), and the limbs compared per stride; plus the
// body model's joints and bones for the stick figure (model or not).
#include <string>

#include "aspace/analysis/ActionModel.h"

namespace aspace::monitor {

struct ModelView {
  /// {"loaded":true, "file", "variant", "m", "keyframes":[...], "manifold":[[c0,c1,c2],...], "limbs":[...]}
  /// with at most `manifold_points` manifold rows (evenly subsampled).
  static std::string json(const analysis::ActionModel& model, const std::string& file, int manifold_points = 100);
  /// {"loaded":false}
  static std::string none();
  /// {"joints":[names], "bones":[[from, to], ...]} of the body model.
  static std::string body();
};

}  // namespace aspace::monitor
