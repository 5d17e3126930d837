#pragma once
// aspace::acquisition — user-defined marker sets from JSON (schema in docs/body-model.md):
//   { "name": "my-lab", "description": "...",
//     "joints": { "pelvis": [["LASI", "RASI", "SACR"]],
//                 "left_hip": [{"LASI": 0.71, "RASI": 0.05, "SACR": 0.24}], ... } }
// Each joint maps to a list of alternatives (tried in order); an alternative is a list of labels
// (plain mean), an object label -> weight, or a single label string.
#include <string>
#include <string_view>

#include "aspace/analysis/MarkerSet.h"

namespace aspace::acquisition {

class MarkerSetFile {
 public:
  /// Throws ReadError("FILE: reason") for unreadable files, bad JSON, unknown joints or weights.
  static analysis::MarkerSet read(const std::string& path);
  /// Parses JSON text; `name` is used in error messages.
  static analysis::MarkerSet parse(std::string_view json_text, const std::string& name);
};

}  // namespace aspace::acquisition
