// aspace inspect FILE... [--json] [--marker-set NAME|FILE] [--up-axis x|y|z] [--rate HZ] [--subject NAME]
// Reads each recording and reports its contents plus what the body model makes of it: marker set,
// missing joints, up axis, posture variant and strides. A file that cannot be read gives
// "error: FILE: reason" on stderr and exit status 1; the other files are still reported.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "Command.h"
#include "FileErrorLine.h"
#include "MarkerSetOption.h"
#include "MarkerSetReport.h"
#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/MarkerSetFile.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace aspace::cli {

namespace {

struct InspectOptions {
  std::vector<std::string> files;
  bool json = false;
  std::string marker_set;
  std::string up_axis;
  double rate = 0.0;
  std::string subject;
};

nlohmann::json describe(const acquisition::Recording& r, const analysis::TrialAnalysis& a) {
  using nlohmann::json;
  json j;
  j["file"] = r.file;
  j["subject"] = r.subject;
  j["format"] = r.format;
  if (r.format == "c3d") {
    j["processor"] = r.processor;
    j["storage"] = r.storage;
  }
  j["rate_hz"] = r.rate();
  j["first_frame"] = r.first_frame;
  j["frames"] = r.frameCount();
  j["markers"] = r.markers.markerCount();
  j["labels"] = r.markers.labels;
  j["units"] = r.units;
  j["up_axis"] = std::string(1, a.up_axis.letter());
  j["up_axis_sign"] = a.up_axis.sign;
  j["up_axis_source"] = a.upAxisSourceName();
  j["up_axis_declared"] = r.declared_up_axis ? json(std::string(1, r.declared_up_axis)) : json(nullptr);
  json events = json::array();
  for (const auto& e : r.events) events.push_back({{"label", e.label}, {"context", e.context}, {"time_s", e.time_s}});
  j["events"] = events;
  j["marker_set"] = a.marker_set.set ? json(a.marker_set.set->name()) : json(nullptr);
  j["marker_set_resolution"] = resolutionJson(a, r.markers.labels);
  j["rate_assumed"] = r.rate_assumed;
  json missing = json::array();
  for (int k = 0; k < analysis::kJointCount; ++k)
    if (!a.marker_set.set || !a.marker_set.binding.resolves(k)) missing.push_back(std::string(analysis::jointName(k)));
  j["joints_missing"] = missing;
  j["posture_variant"] = a.variant ? json(std::string(analysis::BodyModel::variantName(*a.variant))) : json(nullptr);
  j["posture_size"] = a.variant ? analysis::BodyModel::postureSize(*a.variant) : 0;
  j["postures_30hz"] = a.postures.frameCount();
  j["postures_valid"] = a.postures.validCount();
  j["leg_length_m"] = a.postures.leg_length_m;
  json strikes = json::array();
  for (const auto& s : a.detected_strikes) strikes.push_back({{"time_s", s.time_s}, {"side", s.right ? "right" : "left"}});
  j["detected_strikes"] = strikes;
  json strides = json::array();
  for (const auto& s : a.strides)
    strides.push_back({{"start_s", s.start_s},
                       {"end_s", s.end_s},
                       {"source", s.source},
                       {"first_frame_30hz", s.first_frame},
                       {"last_frame_30hz", s.last_frame}});
  j["strides"] = strides;
  std::vector<std::string> warnings = r.warnings;
  for (const auto& w : a.warnings) warnings.push_back(w);
  if (a.marker_set.set && !a.variant)
    warnings.push_back("no posture: the joints never give the lower body in one frame; " + markerSetFileHint(r.file));
  else if (!a.marker_set.set)
    warnings.push_back("no marker set resolves the pelvis from the " + std::to_string(r.markers.markerCount()) +
                       " labels; " + markerSetFileHint(r.file));
  const auto declared = analysis::UpAxis::declared(r.declared_up_axis);
  if (declared && a.up_axis_detected && declared->axis != a.up_axis.axis)
    warnings.push_back(std::string("the file declares ") + r.declared_up_axis + " up but the body stands along " +
                       a.up_axis.letter() + "; using the detected axis");
  if (!warnings.empty()) j["warnings"] = warnings;
  return j;
}

void printText(const nlohmann::json& j, std::ostream& out) {
  out << j["file"].get<std::string>() << "\n";
  out << "  format      " << j["format"].get<std::string>();
  if (j.contains("processor")) out << " (" << j["processor"].get<std::string>() << ", " << j["storage"].get<std::string>() << ")";
  out << "\n";
  out << "  frames      " << j["frames"] << " at " << j["rate_hz"] << " Hz, first frame " << j["first_frame"] << "\n";
  out << "  markers     " << j["markers"] << " (units " << j["units"].get<std::string>() << ")\n";
  out << "  up axis     " << (j["up_axis_sign"].get<int>() < 0 ? "-" : "+") << j["up_axis"].get<std::string>() << " ("
      << j["up_axis_source"].get<std::string>() << ")\n";
  out << "  events      " << j["events"].size() << "\n";
  out << "  marker set  " << (j["marker_set"].is_null() ? std::string("none") : j["marker_set"].get<std::string>());
  const auto& res = j["marker_set_resolution"];
  if (!res["winner"].is_null()) out << " (" << res["winner"]["resolved"] << " joints)";
  if (!res["runner_up"].is_null())
    out << ", runner-up " << res["runner_up"]["name"].get<std::string>() << " (" << res["runner_up"]["resolved"] << ")";
  out << "\n";
  if (!res["winner"].is_null())
    for (const auto& [joint, used] : res["winner"]["joints"].items()) {
      out << "    " << joint << ":";
      for (const auto& l : used) out << " " << l.get<std::string>();
      out << "\n";
    }
  out << "  missing     ";
  if (j["joints_missing"].empty()) out << "none";
  for (const auto& m : j["joints_missing"]) out << m.get<std::string>() << " ";
  out << "\n";
  out << "  postures    "
      << (j["posture_variant"].is_null() ? std::string("none") : j["posture_variant"].get<std::string>() + " body")
      << ", " << j["postures_valid"] << " of " << j["postures_30hz"] << " frames at 30 Hz valid\n";
  out << "  strides     " << j["strides"].size() << "\n";
  for (const auto& s : j["strides"]) {
    char line[128];
    std::snprintf(line, sizeof line, "    %.3f - %.3f s  (%s)\n", s["start_s"].get<double>(), s["end_s"].get<double>(),
                  s["source"].get<std::string>().c_str());
    out << line;
  }
  if (j.contains("warnings"))
    for (const auto& w : j["warnings"]) out << "  warning     " << w.get<std::string>() << "\n";
}

int run(const InspectOptions& o) {
  analysis::TrialAnalyser::Options ao;
  const MarkerSetSelection selection = selectMarkerSet(o.marker_set);  // errors -> main prints them
  ao.marker_set = selection.set;
  acquisition::ReadOptions read;
  read.rate_hz = o.rate;
  read.subject = o.subject;
  if (!o.up_axis.empty()) ao.up_axis = analysis::UpAxis{o.up_axis == "x" ? 0 : o.up_axis == "y" ? 1 : 2, 1};
  nlohmann::json all = nlohmann::json::array();
  int status = 0;
  for (const auto& file : o.files) {
    try {
      for (const acquisition::Recording& r : acquisition::readSubjects(file, read)) {
        analysis::TrialAnalyser::Options per_file = ao;
        per_file.declared_up_axis = r.declared_up_axis;
        per_file.label_kind = r.labelKind();
        const auto a =
            analysis::TrialAnalyser(per_file).analyse(r.markers, r.timeOfRow(0), acquisition::footStrikeTimes(r, true));
        nlohmann::json j = describe(r, a);
        if (o.json)
          all.push_back(std::move(j));
        else
          printText(j, std::cout);
      }
    } catch (const std::exception& e) {
      std::cerr << "error: " << fileErrorLine(file, e) << "\n";
      status = 1;
    }
  }
  if (o.json)  // readers give UTF-8 (RecordingText); "replace" keeps a stray byte from ever throwing here
    std::cout << (o.files.size() == 1 && all.size() == 1 ? all[0] : all).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return status;
}

}  // namespace

ASPACE_REGISTER_COMMAND(inspect, "inspect", "Describe recordings: format, markers, events, marker set, strides",
                        [](CLI::App& sub) -> std::function<int()> {
                          auto o = std::make_shared<InspectOptions>();
                          sub.add_option("files", o->files, "Recordings (C3D, TRC, AMC, BVH)")->required();
                          sub.add_flag("--json", o->json, "One JSON object per file (an array for several)");
                          sub.add_option("--marker-set", o->marker_set, "Preset name or JSON marker-set file");
                          sub.add_option("--rate", o->rate, "Frame rate when the file states none (AMC) or states it wrongly")
                              ->check(CLI::PositiveNumber);
                          sub.add_option("--subject", o->subject, "Several subjects in a file: only this one");
                          sub.add_option("--up-axis", o->up_axis, "Vertical axis of the lab (default: detected)")
                              ->check(CLI::IsMember({"x", "y", "z"}));
                          return [o] { return run(*o); };
                        });

}  // namespace aspace::cli
