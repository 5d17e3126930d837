#include "MarkerSetOption.h"

#include <filesystem>
#include <stdexcept>

#include "aspace/acquisition/MarkerSetFile.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"
#include "aspace/analysis/MarkerSetCatalog.h"

namespace aspace::cli {

MarkerSetSelection selectMarkerSet(const std::string& option) {
  MarkerSetSelection s;
  if (option.empty()) return s;
  if ((s.set = analysis::MarkerSetCatalog::find(option))) return s;
  std::error_code ec;
  if (!std::filesystem::exists(option, ec))
    throw std::invalid_argument("--marker-set " + option + ": neither a preset (" + analysis::MarkerSetCatalog::names() +
                                ") nor an existing file");
  if (!std::filesystem::is_regular_file(option, ec))
    throw acquisition::ReadError(option, "not a regular file; expected a marker-set JSON file");
  s.json = acquisition::readTextFile(option);
  s.owned = std::make_shared<const analysis::MarkerSet>(acquisition::MarkerSetFile::parse(s.json, option));
  s.set = s.owned.get();
  s.file = option;
  return s;
}

}  // namespace aspace::cli
