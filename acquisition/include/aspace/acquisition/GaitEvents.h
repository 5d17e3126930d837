#pragma once
// aspace::acquisition — foot-strike and foot-off times from a recording's stored events: C3D EVENT
// entries labelled "Foot Strike" / "Foot Off" (any case) with context Left/Right, and header events
// RHS/LHS, RTO/LTO (Motion Analysis style, "right/left heel strike, toe off").
#include <vector>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Foot-strike times of one side on the file clock, sorted, duplicates within 1 ms removed.
std::vector<double> footStrikeTimes(const Recording& recording, bool right);
/// Foot-off times of one side, the same way.
std::vector<double> footOffTimes(const Recording& recording, bool right);

}  // namespace aspace::acquisition
