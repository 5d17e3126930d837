#pragma once
// cli — `--marker-set PRESET|FILE`, the same on every command that reads recordings (inspect,
// train, evaluate, compare, capture): a preset name, or a user marker-set JSON file
// (acquisition::MarkerSetFile). The file's text is kept so the set can travel with a session
// (SessionInfo.marker_set_json) to the online stage and into recordings.
#include <memory>
#include <string>

#include "aspace/analysis/MarkerSet.h"

namespace aspace::cli {

struct MarkerSetSelection {
  const analysis::MarkerSet* set = nullptr;  ///< null: choose a preset per file
  std::shared_ptr<const analysis::MarkerSet> owned;  ///< a user file's set (set points into it)
  std::string file;  ///< the user file's path ("" for a preset or none)
  std::string json;  ///< the user file's text ("" for a preset or none)

  bool userFile() const { return !file.empty(); }
};

/// Empty option: nothing chosen. A preset name: that preset. Otherwise a file: read and checked by
/// MarkerSetFile (acquisition::ReadError "FILE: reason" when it cannot be used). Throws
/// std::invalid_argument "--marker-set X: neither a preset (...) nor an existing file".
MarkerSetSelection selectMarkerSet(const std::string& option);

}  // namespace aspace::cli
