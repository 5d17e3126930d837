#pragma once
// aspace::analysis — the one conversion between the radians computed in and the degrees shown
// (comparisons, clinical angles, the monitor's and the demo's limb deviations).
#include <numbers>

namespace aspace::analysis {

inline constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

}  // namespace aspace::analysis
