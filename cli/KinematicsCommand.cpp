// aspace kinematics FILE... [--csv OUT.csv] [--validate] [--markdown] [--json]
// Clinical joint angles (Plug-in Gait conventions, docs/kinematics.md) of each recording: one CSV row
// per frame (time_s, then <side>_<joint>_<flexion|abduction|rotation>_deg, pelvis_<tilt|obliquity|
// rotation>_deg, <side>_foot_progression_deg; a leading `file` column when several files are given).
// Angles a file's markers do not allow are empty columns, and the command says which markers are
// missing. --validate compares with the angles the file already stores (Vicon's Plug-in Gait output):
// RMS difference and correlation per angle, and whether the targets are met (sagittal hip, knee,
// ankle within 3° and r >= 0.95; every other angle within 5°). --markdown prints that as the table
// of docs/kinematics.md. A file that cannot be read gives "error: FILE: reason" and exit status 1;
// the other files are still processed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ClinicalRecording.h"
#include "Command.h"
#include "FileErrorLine.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"

namespace aspace::cli {
// Named, not anonymous: the command files are compiled in unity batches, where file-local helpers
// of different commands (run, fixed, ...) would otherwise meet in one translation unit.
namespace kinematics_command {

using analysis::kClinicalChannelCount;
using analysis::kClinicalJointCount;

struct KinematicsOptions {
  std::vector<std::string> files;
  std::string csv;
  bool validate = false;
  bool markdown = false;
  bool json = false;
};

constexpr double kSagittalTargetDeg = 3.0;
constexpr double kSagittalMinCorrelation = 0.95;
constexpr double kOtherTargetDeg = 5.0;

bool isSagittalTarget(int channel) {
  using C = analysis::ClinicalChannel;
  for (C c : {C::LeftHipFlexion, C::LeftKneeFlexion, C::LeftAnkleFlexion, C::RightHipFlexion, C::RightKneeFlexion,
              C::RightAnkleFlexion})
    if (channel == static_cast<int>(c)) return true;
  return false;
}

bool meetsTarget(const StoredAgreement& a) {
  if (a.frames == 0) return false;
  if (isSagittalTarget(a.channel)) return a.rms <= kSagittalTargetDeg && a.correlation >= kSagittalMinCorrelation;
  return a.rms <= kOtherTargetDeg;
}

struct FileResult {
  std::string file;
  acquisition::Recording recording;
  ClinicalRecording clinical;
  std::vector<StoredAgreement> stored;
  std::vector<StoredCentre> centres;
};

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void writeCsv(const std::vector<FileResult>& results, const std::string& path, bool several) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  if (several) out << "file,";
  out << "time_s";
  for (int c = 0; c < kClinicalChannelCount; ++c) out << "," << analysis::clinicalChannelName(c) << "_deg";
  out << "\n";
  char cell[48];
  for (const auto& r : results) {
    std::string file = r.file;
    std::replace(file.begin(), file.end(), ',', ';');
    for (int f = 0; f < r.recording.frameCount(); ++f) {
      if (several) out << file << ",";
      std::snprintf(cell, sizeof cell, "%.6f", r.recording.timeOfRow(f));
      out << cell;
      for (int c = 0; c < kClinicalChannelCount; ++c) {
        const double v = r.clinical.angles(f, c);
        out << ",";
        if (std::isfinite(v)) {
          std::snprintf(cell, sizeof cell, "%.4f", v);
          out << cell;
        }
      }
      out << "\n";
    }
  }
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

nlohmann::json describe(const FileResult& r, bool validate) {
  using nlohmann::json;
  json j;
  j["file"] = r.file;
  j["model"] = r.clinical.model.empty() ? json(nullptr) : json(r.clinical.model);
  j["frames"] = r.recording.frameCount();
  j["rate_hz"] = r.recording.rate();
  json available = json::array(), unavailable = json::object();
  for (int k = 0; k < kClinicalJointCount; ++k) {
    const std::string name(analysis::clinicalJointName(k));
    if (r.clinical.unavailable[k].empty()) available.push_back(name);
    else unavailable[name] = r.clinical.unavailable[k];
  }
  j["available"] = available;
  j["unavailable"] = unavailable;
  j["notes"] = r.clinical.notes;
  if (validate) {
    json stored = json::array();
    for (const auto& a : r.stored) {
      json e = {{"channel", std::string(analysis::clinicalChannelName(a.channel))}, {"reference", a.reference},
                {"frames", a.frames}, {"target_deg", isSagittalTarget(a.channel) ? kSagittalTargetDeg : kOtherTargetDeg},
                {"target_met", meetsTarget(a)}};
      if (a.frames > 0) {
        e["rms_deg"] = a.rms;
        e["bias_deg"] = a.bias;
        e["r"] = a.correlation;
      }
      stored.push_back(e);
    }
    j["stored_angles"] = stored;
    json centres = json::array();
    for (const auto& c : r.centres)
      centres.push_back({{"centre", c.centre}, {"reference", c.reference}, {"frames", c.frames}, {"mean_mm", c.meanMm},
                         {"max_mm", c.maxMm}});
    j["stored_joint_centres"] = centres;
  }
  return j;
}

void printText(const FileResult& r, bool validate, std::ostream& out) {
  out << r.file << "\n";
  out << "  model       " << (r.clinical.model.empty() ? "none" : r.clinical.model) << "\n";
  out << "  frames      " << r.recording.frameCount() << " at " << r.recording.rate() << " Hz\n";
  out << "  angles      ";
  int n = 0;
  for (int k = 0; k < kClinicalJointCount; ++k)
    if (r.clinical.unavailable[k].empty()) out << (n++ ? " " : "") << analysis::clinicalJointName(k);
  out << (n ? "" : "none") << "\n";
  for (const auto& note : r.clinical.notes) out << "  note        " << note << "\n";
  if (!validate) return;
  if (r.stored.empty()) {
    out << "  stored      the file stores no Plug-in Gait angles to compare with\n";
    return;
  }
  out << "  stored angles (ours - file's): RMS deg, bias deg, r, target\n";
  for (const auto& a : r.stored) {
    char line[200];
    if (a.frames == 0)
      std::snprintf(line, sizeof line, "    %-24s %-24s no common frame\n", std::string(analysis::clinicalChannelName(a.channel)).c_str(),
                    a.reference.c_str());
    else
      std::snprintf(line, sizeof line, "    %-24s %-24s %7.2f %7.2f %6.3f  %s\n",
                    std::string(analysis::clinicalChannelName(a.channel)).c_str(), a.reference.c_str(), a.rms, a.bias,
                    a.correlation, meetsTarget(a) ? "met" : "NOT met");
    out << line;
  }
  for (const auto& c : r.centres) {
    char line[160];
    std::snprintf(line, sizeof line, "    %-24s %-24s %7.1f mm mean, %.1f mm max, from the file's centre\n", (c.centre + " centre").c_str(),
                  c.reference.c_str(), c.meanMm, c.maxMm);
    out << line;
  }
}

// The validation table of docs/kinematics.md: one row per file and joint, one column per plane.
std::string markdownTable(const std::vector<FileResult>& results) {
  std::ostringstream out;
  out << "| file | joint | frames | sagittal RMS ° / r | frontal RMS ° / r | transverse RMS ° / r | targets |\n";
  out << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    std::string file = r.file;
    const auto data = file.find("data/");
    if (data != std::string::npos) file = file.substr(data + 5);
    for (int k = 0; k < kClinicalJointCount; ++k) {
      const int first = analysis::clinicalJointFirstChannel(k), count = analysis::clinicalJointChannelCount(k);
      std::vector<const StoredAgreement*> cells(3, nullptr);
      for (const auto& a : r.stored)
        if (analysis::clinicalJointOf(a.channel) == k) cells[count == 1 ? 2 : a.channel - first] = &a;
      if (cells[0] == nullptr && cells[1] == nullptr && cells[2] == nullptr) continue;
      out << "| " << file << " | " << analysis::clinicalJointName(k) << (count == 1 ? " progression" : "") << " | ";
      if (!r.clinical.unavailable[k].empty()) {
        out << "0 | – | – | – | not computed: " << r.clinical.unavailable[k] << " |\n";
        continue;
      }
      int frames = 0;
      bool met = true;
      for (const auto* c : cells)
        if (c) frames = std::max(frames, c->frames), met = met && meetsTarget(*c);
      out << frames << " | ";
      for (const auto* c : cells)
        out << (c && c->frames > 0 ? fixed(c->rms, 2) + " / " + fixed(c->correlation, 3) : std::string("–")) << " | ";
      out << (met ? "met" : "not met") << " |\n";
    }
  }
  return out.str();
}

int run(const KinematicsOptions& o) {
  std::vector<FileResult> results;
  int status = 0;
  for (const auto& file : o.files) {
    try {
      FileResult r;
      r.file = file;
      r.recording = acquisition::readRecording(file);
      r.clinical = clinicalAngles(r.recording);
      if (o.validate || o.markdown) {
        r.stored = compareWithStored(r.recording, r.clinical);
        r.centres = compareCentresWithStored(r.recording, r.clinical);
      }
      for (int k = 0; k < kClinicalJointCount; ++k)
        if (!r.clinical.unavailable[k].empty())
          std::cerr << file << ": " << analysis::clinicalJointName(k) << ": not available: " << r.clinical.unavailable[k] << "\n";
      results.push_back(std::move(r));
    } catch (const std::exception& e) {
      std::cerr << "error: " << fileErrorLine(file, e) << "\n";
      status = 1;
    }
  }
  if (!o.csv.empty() && !results.empty()) {
    try {
      writeCsv(results, o.csv, o.files.size() > 1);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 1;
    }
  }
  if (o.markdown) {
    std::cout << markdownTable(results);
  } else if (o.json) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& r : results) all.push_back(describe(r, o.validate));
    std::cout << (o.files.size() == 1 && all.size() == 1 ? all[0] : all).dump(2) << "\n";
  } else {
    for (const auto& r : results) printText(r, o.validate, std::cout);
  }
  return status;
}

}  // namespace kinematics_command

ASPACE_REGISTER_COMMAND(kinematics, "kinematics",
                        "Clinical joint angles (Plug-in Gait conventions) per frame; --validate against stored Vicon angles",
                        [](CLI::App& sub) -> std::function<int()> {
                          auto o = std::make_shared<kinematics_command::KinematicsOptions>();
                          sub.add_option("files", o->files, "Recordings (C3D, TRC, AMC, BVH)")->required();
                          sub.add_option("--csv", o->csv, "Write one row per frame (a `file` column first for several files)");
                          sub.add_flag("--validate", o->validate,
                                       "Compare with the Plug-in Gait angles the file stores (RMS, r, targets)");
                          sub.add_flag("--markdown", o->markdown, "Print the validation as a Markdown table (docs/kinematics.md)");
                          sub.add_flag("--json", o->json, "One JSON object per file (an array for several)");
                          return [o] { return kinematics_command::run(*o); };
                        });

}  // namespace aspace::cli
