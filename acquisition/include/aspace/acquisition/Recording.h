#pragma once
// aspace::acquisition — turns recordings (C3D, TRC, ASF/AMC, BVH) and devices into marker frames.
// May use: analysis types, proto, libusb. Knows nothing of joints, postures or sockets.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/analysis/MarkerSequence.h"
#include "aspace/analysis/MarkerSet.h"

namespace aspace::acquisition {

/// A labelled event stored in a recording (C3D EVENT group, header events, ...).
/// time_s is on the file's clock: frame number n (first_frame <= n) lies at (n - 1) / rate_hz.
struct RecordingEvent {
  std::string label;    ///< e.g. "Foot Strike", "Foot Off"
  std::string context;  ///< e.g. "Right", "Left", "General"
  double time_s = 0.0;
  std::string description;  ///< C3D EVENT:DESCRIPTIONS ("" when the file has none)
  std::string subject;      ///< C3D EVENT:SUBJECTS: whose event it is ("" = not said)
};

/// A parameter as the file stores it (C3D: GROUP:NAME, e.g. PROCESSING:LLEGLENGTH, SEG:MARKER_DIAMETER).
struct RecordingParameter {
  std::string group;  ///< upper case
  std::string name;   ///< upper case, as stored (may hold spaces: "MARKER DIAMETER")
  std::vector<double> numbers;       ///< numeric values in storage order (empty for text)
  std::vector<std::string> strings;  ///< text values, trimmed (empty for numbers)
};

/// Model outputs a file stores as points beside the markers (C3D POINT:ANGLES, FORCES, MOMENTS,
/// POWERS, ... named by POINT:TYPE_GROUPS): three values per frame in their own units (angles in
/// degrees, forces in N, ...), never scaled to metres. Each is also in Recording::markers under the
/// same label, scaled like a coordinate there, which is meaningless for it: read it here.
struct PointQuantities {
  using Values = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<std::string> labels;  ///< as in Recording::markers (e.g. "LHipAngles", "A22:LKneeAngles")
  std::vector<std::string> kinds;   ///< per label, singular lower case: "angle", "force", "moment", "power"
  std::vector<std::string> units;   ///< per label, as the file states them ("deg", "N", "Nmm", "W")
  Values values;                    ///< frames x (3 * labels); NaN where the point is missing

  int count() const { return static_cast<int>(labels.size()); }
  /// Index of the quantity with exactly this label, or -1.
  int indexOf(std::string_view label) const;
};

/// Skeleton formats (ASF/AMC, BVH): the orientation of the segment each labelled point belongs to
/// (AMC: the bone ending at the point; BVH: the joint's own frame), as the rotation from the
/// skeleton's rest pose (zero motion values) to the frame's pose, in the recording's frame.
struct SegmentOrientations {
  using Quaternions = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Quaternions rotations;  ///< frames x (4 * markers): w, x, y, z per marker, unit quaternions
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> rest;  ///< markers x 3: rest-pose positions, metres

  bool empty() const { return rotations.size() == 0; }
};

/// One recording, whatever its format, as readers return it.
struct Recording {
  std::string file;     ///< path as given
  std::string format;   ///< c3d, trc, amc, bvh
  std::string processor;  ///< C3D only: intel, dec, mips
  std::string storage;    ///< C3D only: int, float
  std::string units;      ///< units as stored in the file (mm, m, cm, inches...); markers are metres
  int first_frame = 1;    ///< frame number of row 0 of markers
  analysis::MarkerSequence markers;  ///< labels, rate, positions in metres, missing flags
  std::vector<RecordingEvent> events;
  std::string subject;
  std::string manufacturer;
  /// Up axis the file declares ('x','y','z') or 0 when it does not say.
  char declared_up_axis = 0;
  /// Problems the reader tolerated (e.g. header frame count disagreeing with data) and what it
  /// assumed (a rate the file does not state).
  std::vector<std::string> warnings;
  /// Every parameter the file stores (C3D); empty for formats without parameters.
  std::vector<RecordingParameter> parameters;
  /// Non-marker points in their own units (C3D model outputs); empty when there are none.
  PointQuantities quantities;
  /// Skeleton formats only: segment orientations per frame (empty for marker formats).
  SegmentOrientations orientations;

  /// The file states no rate: markers.rate_hz is the reader's default (ReadOptions::rate_hz sets it).
  bool rate_assumed = false;

  /// What the labels are: skin markers, or a skeleton's bone ends (AMC) or joint origins (BVH).
  analysis::LabelKind labelKind() const {
    return format == "amc" ? analysis::LabelKind::BoneEnds
           : format == "bvh" ? analysis::LabelKind::JointOrigins
                             : analysis::LabelKind::Markers;
  }

  double rate() const { return markers.rate_hz; }
  int frameCount() const { return markers.frameCount(); }
  /// Time of row `row` of markers on the file's clock.
  double timeOfRow(int row) const { return (first_frame - 1 + row) / markers.rate_hz; }
  /// The parameter GROUP:NAME (case-insensitive), or nullptr.
  const RecordingParameter* parameter(std::string_view group, std::string_view name) const;
  /// First value of a numeric parameter; empty when absent, not numeric or not finite.
  std::optional<double> number(std::string_view group, std::string_view name) const;
};

}  // namespace aspace::acquisition
