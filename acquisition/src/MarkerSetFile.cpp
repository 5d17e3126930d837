#include "aspace/acquisition/MarkerSetFile.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"
#include "aspace/analysis/LabelNormaliser.h"

namespace aspace::acquisition {

namespace {
using nlohmann::json;

analysis::MarkerSet::Definition alternative(const json& a, const std::string& file, const std::string& joint) {
  analysis::MarkerSet::Definition d;
  auto fail = [&](const std::string& why) { throw ReadError(file, "joint \"" + joint + "\": " + why); };
  auto label = [&](const std::string& l) {
    if (analysis::LabelNormaliser::literal(l).empty()) fail("expected a marker label, found the empty label \"" + l + "\"");
    return l;
  };
  if (a.is_string()) {
    d.push_back({label(a.get<std::string>()), 1.0});
  } else if (a.is_array()) {
    for (const auto& l : a) {
      if (!l.is_string()) fail("expected a marker label (string) in the list, found " + std::string(l.type_name()));
      d.push_back({label(l.get<std::string>()), 1.0});
    }
  } else if (a.is_object()) {
    for (const auto& [l, w] : a.items()) {
      if (!w.is_number()) fail("expected a number as the weight of \"" + l + "\", found " + std::string(w.type_name()));
      const double weight = w.get<double>();
      if (!std::isfinite(weight)) fail("expected a finite weight for \"" + l + "\", found " + w.dump());
      d.push_back({label(l), weight});
    }
  } else {
    fail("expected a label, a list of labels or an object label -> weight, found " + std::string(a.type_name()));
  }
  if (d.empty()) fail("expected at least one marker in an alternative, found none");
  double total = 0.0;
  for (const auto& m : d) total += m.weight;
  if (!(total > 0.0)) {
    std::ostringstream t;
    t << total;
    fail("expected weights with a positive sum, found " + t.str());
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t k = i + 1; k < d.size(); ++k)
      if (analysis::LabelNormaliser::literal(d[i].label) == analysis::LabelNormaliser::literal(d[k].label))
        fail("label \"" + d[k].label + "\" given twice in one alternative" +
             (d[i].label == d[k].label ? std::string() : " (as \"" + d[i].label + "\")"));
  // A left joint made only of right-side labels (or the reverse) is a slip, not a definition.
  const bool left = joint.starts_with("left_"), right = joint.starts_with("right_");
  if (left || right) {
    bool all_opposite = true;
    for (const auto& m : d) all_opposite = all_opposite && analysis::LabelNormaliser::parse(m.label).side == (left ? 'R' : 'L');
    if (all_opposite)
      fail("every label of the alternative is a " + std::string(left ? "right" : "left") + "-side marker (" + d[0].label +
           (d.size() > 1 ? ", ..." : "") + ") for a " + std::string(left ? "left" : "right") + " joint");
  }
  return d;
}

// JSON objects are maps: a key written twice would silently keep the last. Refuse it instead.
json parseRejectingDuplicateKeys(std::string_view text, const std::string& file) {
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    else if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    else if (event == json::parse_event_t::key && !keys.empty() && duplicate.empty()) {
      const std::string k = parsed.get<std::string>();
      if (!keys.back().insert(k).second) duplicate = k;
    }
    return true;
  };
  json doc;
  try {
    doc = json::parse(text.begin(), text.end(), cb);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by fuzz_model_files).
    throw ReadError(file, std::string("invalid JSON: ") + e.what());
  }
  if (!duplicate.empty()) throw ReadError(file, "key \"" + duplicate + "\" given twice in one object");
  return doc;
}

}  // namespace

analysis::MarkerSet MarkerSetFile::parse(std::string_view text, const std::string& file) {
  const json doc = parseRejectingDuplicateKeys(text, file);
  if (!doc.is_object()) throw ReadError(file, "expected a JSON object at the top level, found " + std::string(doc.type_name()));
  if (!doc.contains("name") || !doc["name"].is_string())
    throw ReadError(file, "expected a string \"name\"");
  if (doc["name"].get<std::string>().empty()) throw ReadError(file, "expected a non-empty \"name\"");
  if (!doc.contains("joints") || !doc["joints"].is_object())
    throw ReadError(file, "expected an object \"joints\" mapping joint names to marker lists");
  std::string description;
  if (doc.contains("description") && doc["description"].is_string()) description = doc["description"];
  analysis::LabelKind kind = analysis::LabelKind::Markers;
  if (doc.contains("kind")) {
    const std::string k = doc["kind"].is_string() ? doc["kind"].get<std::string>() : std::string();
    if (k == "markers") kind = analysis::LabelKind::Markers;
    else if (k == "bone-ends") kind = analysis::LabelKind::BoneEnds;
    else if (k == "joint-origins") kind = analysis::LabelKind::JointOrigins;
    else throw ReadError(file, "\"kind\": expected markers, bone-ends or joint-origins, found " + doc["kind"].dump());
  }
  analysis::MarkerSet set(doc["name"].get<std::string>(), description, kind);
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
  // One label standing alone for two body joints gives a limb of length zero.
  for (int a = 0; a < analysis::kJointCount; ++a)
    for (int b = a + 1; b < analysis::kJointCount; ++b)
      for (const auto& da : set.definitions(static_cast<analysis::Joint>(a)))
        for (const auto& db : set.definitions(static_cast<analysis::Joint>(b)))
          if (da.size() == 1 && db.size() == 1 &&
              analysis::LabelNormaliser::literal(da[0].label) == analysis::LabelNormaliser::literal(db[0].label))
            throw ReadError(file, "label \"" + da[0].label + "\" maps to two joints: " +
                                      std::string(analysis::jointName(a)) + " and " + std::string(analysis::jointName(b)));
  return set;
}

analysis::MarkerSet MarkerSetFile::read(const std::string& path) {
  return parse(readTextFile(path, 16u << 20, "marker-set file"), path);  // regular files only, at most 16 MiB
}

std::string MarkerSetFile::write(const analysis::MarkerSet& set, const json& extra) {
  json doc = json::object();
  doc["name"] = set.name();
  if (!set.description().empty()) doc["description"] = set.description();
  if (set.kind() != analysis::LabelKind::Markers && set.kind() != analysis::LabelKind::Any)
    doc["kind"] = std::string(analysis::labelKindName(set.kind()));
  json joints = json::object();
  for (int j = 0; j < analysis::kLandmarkCount; ++j) {
    const auto& defs = set.definitions(static_cast<analysis::Joint>(j));
    if (defs.empty()) continue;
    json alts = json::array();
    for (const auto& d : defs) {
      bool plain = true;
      for (const auto& m : d) plain = plain && m.weight == d.front().weight;
      if (plain) {
        json labels = json::array();
        for (const auto& m : d) labels.push_back(m.label);
        alts.push_back(labels);
      } else {
        json weights = json::object();
        for (const auto& m : d) weights[m.label] = m.weight;
        alts.push_back(weights);
      }
    }
    joints[std::string(analysis::jointName(j))] = alts;
  }
  doc["joints"] = joints;
  for (const auto& [k, v] : extra.items()) doc[k] = v;
  return doc.dump(2) + "\n";
}

}  // namespace aspace::acquisition
