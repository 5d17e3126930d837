#pragma once
// aspace::acquisition — user-defined marker sets from JSON (schema in docs/body-model.md):
//   { "name": "my-lab", "description": "...", "kind": "markers",
//     "joints": { "pelvis": [["LASI", "RASI", "SACR"]],
//                 "left_hip": [{"LASI": 0.71, "RASI": 0.05, "SACR": 0.24}], ... } }
// Each joint maps to a list of alternatives (tried in order); an alternative is a list of labels
// (plain mean), an object label -> weight (an affine combination: weights may be negative to
// extrapolate, their sum must be positive), or a single label string. "kind" (optional) says what
// the labels are: markers (default), bone-ends (ASF/AMC), joint-origins (BVH). Other top-level
// keys ("candidates", "_comment", ...) are kept for people and ignored.
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "aspace/analysis/MarkerSet.h"

namespace aspace::acquisition {

class MarkerSetFile {
 public:
  /// Throws ReadError("FILE: reason") for unreadable files, bad JSON, a key given twice, unknown
  /// joints, bad weights, and contradictions: a label twice in one alternative, a left joint from
  /// right-side labels only (or the reverse), one label as the only marker of two joints.
  static analysis::MarkerSet read(const std::string& path);
  /// Parses JSON text; `name` is used in error messages.
  static analysis::MarkerSet parse(std::string_view json_text, const std::string& name);
  /// The JSON document of a set (the format parse() reads), with `extra` top-level keys merged in.
  static std::string write(const analysis::MarkerSet& set, const nlohmann::json& extra);
};

}  // namespace aspace::acquisition
