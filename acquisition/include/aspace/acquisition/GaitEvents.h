#pragma once
// aspace::acquisition — foot-strike times from a recording's stored events: C3D EVENT entries
// labelled "Foot Strike" (any case) with context Left/Right, and header events RHS/LHS (Motion
// Analysis style, "right/left heel strike").
#include <vector>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Foot-strike times of one side on the file clock, sorted, duplicates within 1 ms removed.
std::vector<double> footStrikeTimes(const Recording& recording, bool right);

}  // namespace aspace::acquisition
