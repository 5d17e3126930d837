#include "aspace/acquisition/MarkerSetFile.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {

namespace {
using nlohmann::json;

analysis::MarkerSet::Definition alternative(const json& a, const std::string& file, const std::string& joint) {
  analysis::MarkerSet::Definition d;
  auto fail = [&](const std::string& why) { throw ReadError(file, "joint \"" + joint + "\": " + why); };
  if (a.is_string()) {
    d.push_back({a.get<std::string>(), 1.0});
  } else if (a.is_array()) {
    for (const auto& l : a) {
      if (!l.is_string()) fail("expected a marker label (string) in the list, found " + std::string(l.type_name()));
      d.push_back({l.get<std::string>(), 1.0});
    }
  } else if (a.is_object()) {
    for (const auto& [label, w] : a.items()) {
      if (!w.is_number()) fail("expected a number as the weight of \"" + label + "\", found " + std::string(w.type_name()));
      const double weight = w.get<double>();
      if (!std::isfinite(weight) || weight < 0.0)
        fail("expected a finite weight >= 0 for \"" + label + "\", found " + w.dump());
      d.push_back({label, weight});
    }
  } else {
    fail("expected a label, a list of labels or an object label -> weight, found " + std::string(a.type_name()));
  }
  if (d.empty()) fail("expected at least one marker in an alternative, found none");
  double total = 0.0;
  for (const auto& m : d) total += m.weight;
  if (total <= 0.0) fail("expected weights with a positive sum, found 0");
  return d;
}
}  // namespace

analysis::MarkerSet MarkerSetFile::parse(std::string_view text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzz_model_files).
    throw ReadError(file, std::string("invalid JSON: ") + e.what());
  }
  if (!doc.is_object()) throw ReadError(file, "expected a JSON object at the top level, found " + std::string(doc.type_name()));
  if (!doc.contains("name") || !doc["name"].is_string())
    throw ReadError(file, "expected a string \"name\"");
  if (!doc.contains("joints") || !doc["joints"].is_object())
    throw ReadError(file, "expected an object \"joints\" mapping joint names to marker lists");
  std::string description;
  if (doc.contains("description") && doc["description"].is_string()) description = doc["description"];
  analysis::MarkerSet set(doc["name"].get<std::string>(), description);
  for (const auto& [joint_name, alts] : doc["joints"].items()) {
    const int j = analysis::jointFromName(joint_name);
    if (j < 0)
      throw ReadError(file, "unknown joint \"" + joint_name +
                                "\" (expected one of pelvis, left_hip, ..., head, left_heel, right_heel)");
    const auto joint = static_cast<analysis::Joint>(j);
    if (alts.is_array() && !alts.empty() && (alts[0].is_array() || alts[0].is_object())) {
      for (const auto& a : alts) set.define(joint, alternative(a, file, joint_name));
    } else {
      set.define(joint, alternative(alts, file, joint_name));  // one alternative written directly
    }
  }
  return set;
}

analysis::MarkerSet MarkerSetFile::read(const std::string& path) {
  return parse(readTextFile(path, 16u << 20, "marker-set file"), path);  // regular files only, at most 16 MiB
}

}  // namespace aspace::acquisition
