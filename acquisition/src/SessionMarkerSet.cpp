#include "aspace/acquisition/SessionMarkerSet.h"

#include <stdexcept>

#include "aspace/acquisition/MarkerSetFile.h"
#include "aspace/analysis/MarkerSetCatalog.h"

namespace aspace::acquisition {

std::shared_ptr<const analysis::MarkerSet> sessionMarkerSet(const proto::SessionInfo& info) {
  if (!info.marker_set_json().empty()) {
    try {
      return std::make_shared<const analysis::MarkerSet>(
          MarkerSetFile::parse(info.marker_set_json(), "marker set of session " + info.session()));
    } catch (const std::exception& e) {
      throw std::invalid_argument(e.what());
    }
  }
  if (info.marker_set().empty()) return nullptr;
  const analysis::MarkerSet* preset = analysis::MarkerSetCatalog::find(info.marker_set());
  if (!preset)
    throw std::invalid_argument("session " + info.session() + " names marker set '" + info.marker_set() +
                                "', which is not a preset here (" + analysis::MarkerSetCatalog::names() +
                                ") and comes without its JSON");
  return std::shared_ptr<const analysis::MarkerSet>(std::shared_ptr<const analysis::MarkerSet>(), preset);
}

void describeMarkerSet(proto::SessionInfo& info, const analysis::MarkerSet* set, const std::string& json) {
  info.set_marker_set(set ? set->name() : std::string());
  info.set_marker_set_json(set && !json.empty() ? json : std::string());
}

}  // namespace aspace::acquisition
