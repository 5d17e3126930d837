#pragma once
#include <string>

namespace aspace::cli {

/// The bundled data folder (holds amc/cmu and SOURCES.md): the environment variable ASPACE_DATA_DIR
/// if set and not empty; else <folder of the executable>/../share/aspace/data if it exists (an
/// installed aspace); else the source tree's data/ this binary was built from.
std::string dataDirectory();

}  // namespace aspace::cli
