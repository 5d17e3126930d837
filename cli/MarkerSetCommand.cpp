// `aspace marker-set suggest FILE --out SET.json [--subject NAME] [--rate HZ]`: writes a starter
// user marker set for a recording: every joint some preset resolves, with this recording's own
// labels (from the best-ranked preset that resolves it), and for the joints none resolves, the
// labels that look related ("candidates") and the labels no joint uses. The file is checked by
// MarkerSetFile before it is written. `aspace marker-set list` prints the presets.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "MarkerSetReport.h"
#include "aspace/acquisition/MarkerSetFile.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/LabelNormaliser.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace aspace::cli {
namespace {

using nlohmann::json;
using namespace aspace::analysis;

struct SuggestOptions {
  std::string file;
  std::string out;
  std::string subject;
  double rate = 0.0;
  bool force = false;
};

// What a label may be when no preset reads it: landmark codes and words per joint.
struct JointHints {  // owned lists: an initializer_list member would outlive its array (ASan saw it)
  std::vector<std::string_view> landmarks;
  std::vector<std::string_view> words;
};
JointHints hintsFor(int joint) {
  switch (static_cast<Joint>(joint)) {
    case Joint::Pelvis: return {{"ASI", "PSI", "SAC"}, {"pelvis", "pv", "waist", "iliac"}};
    case Joint::LeftHip:
    case Joint::RightHip: return {{"HJC", "HIP", "GTR"}, {"hip", "troch", "upleg", "thigh"}};
    case Joint::LeftKnee:
    case Joint::RightKnee: return {{"KNE", "KNM", "KJC"}, {"knee", "femur", "condyl", "epicond"}};
    case Joint::LeftAnkle:
    case Joint::RightAnkle: return {{"ANK", "ANM", "AJC"}, {"ankle", "mall", "tibia"}};
    case Joint::Thorax: return {{"C7", "CLAV", "STRN", "T8", "T10", "T12"}, {"thorax", "chest", "stern", "spine", "neck"}};
    case Joint::LeftShoulder:
    case Joint::RightShoulder: return {{"SHO"}, {"shoulder", "acrom", "clavicle"}};
    case Joint::LeftElbow:
    case Joint::RightElbow: return {{"ELB", "ELM"}, {"elbow", "humer", "epicond"}};
    case Joint::LeftWrist:
    case Joint::RightWrist: return {{"WRA", "WRB", "WRI"}, {"wrist", "styloid", "radius", "ulna", "hand"}};
    case Joint::Head: return {{"FHD", "BHD", "HDT", "TMP", "EAR"}, {"head", "skull", "temple", "ear"}};
    case Joint::LeftHeel:
    case Joint::RightHeel: return {{"HEE"}, {"heel", "calc", "foot"}};
  }
  return {{}, {}};
}

char sideOf(int joint) {
  const std::string_view n = jointName(joint);
  return n.starts_with("left_") ? 'L' : n.starts_with("right_") ? 'R' : 0;
}

std::vector<std::string> candidates(int joint, const std::vector<std::string>& labels, const std::vector<std::uint8_t>& present) {
  std::vector<std::string> out;
  const JointHints h = hintsFor(joint);
  const char side = sideOf(joint);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!present[i]) continue;
    const LabelParts p = LabelNormaliser::parse(labels[i]);
    if (side && p.side && p.side != side) continue;
    bool related = std::find(h.landmarks.begin(), h.landmarks.end(), p.landmark) != h.landmarks.end();
    for (std::string_view w : h.words) related = related || p.body.find(w) != std::string::npos;
    if (related) out.push_back(labels[i]);
  }
  return out;
}

int runSuggest(const SuggestOptions& o) {
  acquisition::ReadOptions read;
  read.rate_hz = o.rate;
  read.subject = o.subject;
  const std::vector<acquisition::Recording> parts = acquisition::readSubjects(o.file, read);
  if (parts.size() > 1) {
    std::string names;
    for (const auto& p : parts) names += (names.empty() ? "" : ", ") + p.subject;
    throw acquisition::ReadError(o.file, "holds " + std::to_string(parts.size()) + " subjects (" + names +
                                             "); name one with --subject");
  }
  const acquisition::Recording& r = parts.front();
  if (std::filesystem::exists(o.out) && !o.force)
    throw std::invalid_argument(o.out + ": exists; give --force to overwrite it");
  const auto present = MarkerSet::presentMarkers(r.markers);
  const LabelIndex index(r.markers.labels, &present);
  const std::vector<MarkerSetScore> ranking = MarkerSetCatalog::rank(index, r.labelKind());

  const std::string stem = std::filesystem::path(o.file).stem().string();
  MarkerSet set(stem + (r.subject.empty() ? "" : "-" + r.subject) + "-markers",
                "starter marker set written by `aspace marker-set suggest` for " + o.file +
                    "; check every joint before relying on it",
                r.labelKind() == LabelKind::Any ? LabelKind::Markers : r.labelKind());
  json sources = json::object(), open = json::object();
  std::vector<std::uint8_t> used(r.markers.labels.size(), 0);
  for (int j = 0; j < kLandmarkCount; ++j) {
    // The best-ranked preset of this kind of labels that resolves the joint gives its definition,
    // written with this recording's labels and the preset's weights.
    const MarkerSetScore* from = nullptr;
    for (const auto& s : ranking)
      if (s.binding.resolves(j) && (s.eligible || s.why_not == "the pelvis does not resolve")) {
        from = &s;
        break;
      }
    if (!from) {
      const auto c = candidates(j, r.markers.labels, present);
      if (j < kJointCount || !c.empty()) open[std::string(jointName(j))] = c;
      continue;
    }
    MarkerSet::Definition d;
    for (const auto& t : from->binding.alternatives(j).front()) {
      d.push_back({r.markers.labels[static_cast<std::size_t>(t.marker)], t.weight});
      used[static_cast<std::size_t>(t.marker)] = 1;
    }
    set.define(static_cast<Joint>(j), std::move(d));
    sources[std::string(jointName(j))] = from->set->name();
  }
  json unused = json::array();
  for (std::size_t i = 0; i < used.size(); ++i)
    if (!used[i] && present[i]) unused.push_back(r.markers.labels[i]);
  json extra = {{"suggested_from", sources},
                {"candidates", open},
                {"unused_labels", unused},
                {"_comment", "joints under candidates have no definition yet: move them into joints as a list of "
                             "labels (their mean) or an object label -> weight; see docs/body-model.md"}};
  std::string text = acquisition::MarkerSetFile::write(set, extra);
  acquisition::MarkerSetFile::parse(text, o.out);  // what we write must read back
  std::ofstream out(o.out);
  if (!(out << text)) throw std::runtime_error(o.out + ": cannot write");
  int defined = 0;
  for (int j = 0; j < kJointCount; ++j) defined += set.defines(static_cast<Joint>(j)) ? 1 : 0;
  std::cout << o.out << ": " << defined << " of " << kJointCount << " joints defined";
  if (!open.empty()) {
    std::cout << "; to fill in:";
    for (const auto& [joint, c] : open.items()) std::cout << " " << joint << (c.empty() ? "" : " (" + std::to_string(c.size()) + " candidates)");
  }
  std::cout << "\n";
  return 0;
}

int runList() {
  for (const auto& s : MarkerSetCatalog::presets())
    std::cout << s.name() << " [" << labelKindName(s.kind()) << "]: " << s.description() << "\n";
  return 0;
}

std::function<int()> configure(CLI::App& sub) {
  sub.require_subcommand(1);
  auto o = std::make_shared<SuggestOptions>();
  CLI::App* suggest = sub.add_subcommand("suggest", "Write a starter marker-set JSON file for a recording");
  suggest->add_option("FILE", o->file, "Recording (C3D, TRC, AMC, BVH)")->required();
  suggest->add_option("--out,-o", o->out, "Marker-set file to write")->required();
  suggest->add_option("--subject", o->subject, "Several subjects in the file: this one");
  suggest->add_option("--rate", o->rate, "Frame rate when the file states none")->check(CLI::PositiveNumber);
  suggest->add_flag("--force", o->force, "Overwrite --out if it exists");
  CLI::App* list = sub.add_subcommand("list", "List the marker-set presets");
  return [o, suggest, list] {
    if (suggest->parsed()) return runSuggest(*o);
    if (list->parsed()) return runList();
    return 2;
  };
}

}  // namespace

ASPACE_REGISTER_COMMAND(marker_set, "marker-set", "Marker sets: suggest a starter file for a recording, list presets",
                        configure);

}  // namespace aspace::cli
