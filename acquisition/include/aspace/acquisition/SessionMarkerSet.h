#pragma once
// The marker set a session names (SessionInfo.marker_set, and .marker_set_json for a user file,
// wire 1.4), as the online stage and offline tools need it: null when the session names none
// (the receiver chooses from the labels), a preset, or the user set parsed from its JSON.
#include <memory>

#include "aspace/analysis/MarkerSet.h"
#include "aspace/wire.pb.h"

namespace aspace::acquisition {

/// Throws std::invalid_argument naming the session when the named preset is unknown or the JSON
/// does not parse (the message carries MarkerSetFile's reason).
std::shared_ptr<const analysis::MarkerSet> sessionMarkerSet(const proto::SessionInfo& info);

/// Fills info.marker_set (and marker_set_json for a user set given with its file text).
void describeMarkerSet(proto::SessionInfo& info, const analysis::MarkerSet* set, const std::string& json);

}  // namespace aspace::acquisition
