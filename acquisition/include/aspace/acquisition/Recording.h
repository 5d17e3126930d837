#pragma once
// aspace::acquisition — turns recordings (C3D, TRC, ASF/AMC, BVH) and devices into marker frames.
// May use: analysis types, proto, libusb. Knows nothing of joints, postures or sockets.
#include <string>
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
  std::string subject;  ///< C3D EVENT:SUBJECTS: whose event it is ("" = not said)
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
};

}  // namespace aspace::acquisition
