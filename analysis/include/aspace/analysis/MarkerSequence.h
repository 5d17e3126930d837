#pragma once
// aspace::analysis — pure computation on Eigen types (no files, sockets, clocks or threads).
// MarkerSequence is the one in-memory form of labelled marker trajectories that every reader
// produces and every analysis step consumes.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::analysis {

/// Labelled 3-D marker trajectories sampled at a fixed rate, in metres.
/// Row f of `positions` holds x,y,z of marker 0, then marker 1, ... in label order.
/// A missing sample is flagged in `missing` and its coordinates are NaN, so it can never be
/// used as a position by accident ("missing is data, never a zero").
struct MarkerSequence {
  using Positions = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Flags = Eigen::Array<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Residuals = Eigen::Array<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  std::vector<std::string> labels;
  double rate_hz = 0.0;
  Positions positions;  ///< frames x (3 * markers), metres, NaN where missing
  Flags missing;        ///< frames x markers, 1 = missing
  Residuals residual;   ///< frames x markers; -1 missing, 0 unknown/interpolated (may be empty)

  int frameCount() const { return static_cast<int>(positions.rows()); }
  int markerCount() const { return static_cast<int>(labels.size()); }
  /// Allocates frames x markers storage, all samples missing.
  void resize(int frames, int markers);
  bool isMissing(int frame, int marker) const { return missing(frame, marker) != 0; }
  Eigen::Vector3d position(int frame, int marker) const {
    return positions.block<1, 3>(frame, 3 * marker).transpose();
  }
  /// Sets a valid sample (clears the missing flag).
  void setPosition(int frame, int marker, const Eigen::Vector3d& p);
  /// Marks a sample missing (coordinates become NaN).
  void setMissing(int frame, int marker);
  /// Index of the first marker with this exact label, or -1.
  int indexOf(std::string_view label) const;
};

}  // namespace aspace::analysis
