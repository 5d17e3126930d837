#pragma once
// aspace::analysis — a marker set resolved against one recording's labels: marker indices and
// normalised weights per joint, ready to compute joint positions frame by frame with no allocation.
#include <array>
#include <string>
#include <vector>

#include "aspace/analysis/Joint.h"

namespace aspace::analysis {

class MarkerSetBinding {
 public:
  struct Term {
    int marker = -1;
    double weight = 0.0;
  };
  using Alternative = std::vector<Term>;

  MarkerSetBinding() = default;
  MarkerSetBinding(std::string set_name, std::array<std::vector<Alternative>, kLandmarkCount> joints,
                   int marker_count);

  const std::string& setName() const { return set_name_; }
  /// Terms matched by landmark (a synonym or another spelling) rather than literally.
  int synonymTerms() const { return synonym_terms_; }
  /// What the matching noticed and chose (two labels for one landmark, one marker for two
  /// joints), for warnings.
  const std::vector<std::string>& notes() const { return notes_; }
  void setMatchReport(int synonym_terms, std::vector<std::string> notes) {
    synonym_terms_ = synonym_terms;
    notes_ = std::move(notes);
  }
  /// The alternatives of a joint whose labels are all present, in the order they are tried.
  const std::vector<Alternative>& alternatives(int joint) const { return joints_[static_cast<size_t>(joint)]; }
  int markerCount() const { return marker_count_; }
  /// True when at least one alternative of the joint has all its labels present.
  bool resolves(int joint) const { return !joints_[static_cast<size_t>(joint)].empty(); }
  bool resolves(Joint joint) const { return resolves(index(joint)); }
  /// Body-model joints (0..14) resolved.
  int resolvedJointCount() const;
  /// Body-model joints (0..14) the labels cannot provide, in joint order.
  std::vector<Joint> missingJoints() const;
  /// True when the set can give the full-body (37) posture, i.e. all 15 joints resolve.
  bool coversFullBody() const;
  /// True when pelvis, hips, knees and ankles resolve (16-value posture).
  bool coversLowerBody() const;

  /// Joint positions of one frame. `frame_xyz` holds x,y,z per marker (markerCount()*3 values),
  /// NaN where missing. Per joint the first alternative whose markers are all present is used;
  /// otherwise the joint is left invalid (NaN). Allocates nothing.
  void computeJoints(const double* frame_xyz, JointFrame& out) const;

 private:
  std::string set_name_;
  std::array<std::vector<Alternative>, kLandmarkCount> joints_{};
  int marker_count_ = 0;
  int synonym_terms_ = 0;
  std::vector<std::string> notes_;
};

}  // namespace aspace::analysis
