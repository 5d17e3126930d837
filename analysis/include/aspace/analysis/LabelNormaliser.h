#pragma once
// aspace::analysis — what a marker label says, however the lab wrote it: the subject prefix
// (Vicon Nexus `Name:LASI`, OptiTrack Motive `Asset:Label`), the side (L/R/Left/Right, separate
// or glued, at the start or in the middle: `L.ASIS`, `l asi`, `pLeftASI`, `WaistLFront`), and the
// landmark, with the synonyms of common protocols mapped to one code (Plug-in Gait, Helen Hayes /
// Cortex, CAST, Qualisys / ISB, Xsens MVN, Motive, Vicon Blade, OpenSim gait models). Pure string
// work on std types: marker sets match recordings through it, and network sources (NatNet) can use
// it to split and read the labels they receive.
#include <string>
#include <string_view>
#include <vector>

namespace aspace::analysis {

/// One label taken apart.
struct LabelParts {
  std::string subject;   ///< text before the last ':' ("" when none)
  std::string name;      ///< the label without the subject, as written
  char side = 0;         ///< 'L', 'R', or 0 (midline or not stated)
  std::string body;      ///< the rest, lower case, separators dropped ("kneelatepicondyle")
  std::string landmark;  ///< canonical landmark code ("KNE") when the body is a known synonym, else ""

  /// What two labels match on: side, ':', landmark (or body when unknown). "L:KNE", ":C7".
  std::string key() const;
};

class LabelNormaliser {
 public:
  static LabelParts parse(std::string_view label);
  /// The literal form: subject dropped, lower case, separators (space . _ - NUL) dropped.
  /// "Subj:R.Knee" -> "rknee".
  static std::string literal(std::string_view label);
  /// parse(label).key().
  static std::string canonical(std::string_view label);
  /// Subject prefix of a label, "" when none.
  static std::string_view subject(std::string_view label);
  /// The distinct subject prefixes of `labels` in order of first appearance (labels without a
  /// prefix are not counted).
  static std::vector<std::string> subjects(const std::vector<std::string>& labels);
  /// Plain words for a landmark code, for messages ("lateral knee marker"); "" when unknown.
  static std::string_view describe(std::string_view landmark);
  /// The landmark code of a body term ("asis" -> "ASI"), "" when unknown.
  static std::string_view landmarkOf(std::string_view body);
};

}  // namespace aspace::analysis
