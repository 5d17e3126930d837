#pragma once
// aspace::report — writes what a comparison of two walkers found (summary.json, curves.csv and a
// self-contained report.html with Chart.js embedded). ComparisonResult is the plain data the
// writers take: the reference model's pictures (Mahalanobis profile, key-frames, p-action), each
// performer's postures and own p-action in the aSpace, per limb x angle curves with bands, the
// statistics of StrideComparison, and the same comparison under the three alignments.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "aspace/analysis/ActionModel.h"
#include "aspace/analysis/StrideComparison.h"
#include "aspace/report/ClinicalComparison.h"

namespace aspace::report {

struct SkippedItem {
  std::string file;
  std::string reason;
};

struct Performer {
  std::string label;
  std::vector<std::string> files;
  int stridesFound = 0;               ///< strides cut from the files
  int stridesSynchronised = 0;        ///< strides that met every key-frame (used for bands and tests)
  int trials = 0;                     ///< trials (files) those strides come from
  /// The units of inference: "trial", or "walker" when the trials come from several walkers and at
  /// least one walker walked more than one of them (then each walker's strides are one unit).
  std::string unit = "trial";
  int units = 0;                      ///< how many
  struct Walker {
    std::string name;                 ///< "" = not known (the trial is then its own walker)
    std::string source;               ///< "option", "subject", "cmu file name"; "" when not known
    std::string file;                 ///< the trial, when the walker is not known
    int trials = 0, strides = 0;      ///< of the synchronised strides
  };
  std::vector<Walker> walkers;        ///< who walked the synchronised strides, first-seen order
  std::vector<SkippedItem> skipped;   ///< files and strides left out, with the reason
  Eigen::MatrixXd postureProjections; ///< P x 2..3: first aSpace coordinates of the postures (Fig. 7)
  Eigen::MatrixXd ownPAction;         ///< U x m: the performer's own p-action synchronised (Figs. 6, 8); may be empty
  Eigen::MatrixXd ownPActionPosture;  ///< U x n: the same back-projected (Fig. 9 curves); may be empty
  std::string ownPActionNote;         ///< why ownPAction is empty, or its key-frame count
};

/// One alignment method's figures (keyframe, linear, dtw).
struct Alignment {
  std::string method;
  double residualVarianceA = 0.0, residualVarianceB = 0.0;  ///< CurveBand::residualVariance, aSpace units
  double meanSignificantShare = 0.0;
  std::vector<analysis::StrideComparison::Limb> ranking;
  bool inference = false;  ///< the shares come from the trial-level permutation test
};

/// Mean and SD per performer of one posture entry on 0, 1, ..., 100 % of the gait cycle (101 samples),
/// each synchronised stride resampled there before the statistics.
struct PercentCurves {
  Eigen::VectorXd meanA, sdA, meanB, sdB;
};

struct ComparisonResult {
  std::string modelPath;
  std::string variant;
  int m = 0;
  double explainedVariance = 0.0;
  std::vector<double> keyFramePhasePercent;  ///< training % of gait cycle per key-frame
  std::vector<double> keyFrameArcs;          ///< s_k
  std::vector<double> keyFrameManifoldP;     ///< p_k on the mean manifold
  std::vector<double> keyFrameMahalanobis;   ///< d at each key-frame
  Eigen::VectorXd mahalanobisProfile;        ///< S values along the mean manifold, p = i / S (Fig. 5)
  Eigen::MatrixXd meanManifold;              ///< S x m
  Eigen::MatrixXd referencePAction;          ///< U x m, the model's p-action at s = i / U
  Eigen::MatrixXd referenceKeyFrames;        ///< k x m
  analysis::ActionModel::Stability modelStability;  ///< train --bootstrap (resamples 0 = not measured)

  Performer a, b;
  std::vector<std::string> dimensionNames;   ///< n posture entries
  /// U values: % of gait cycle (0 = right foot strike) of each synchronised sample s_i = i / U,
  /// mapped piecewise linearly through the key-frames' (s_k, training % of cycle).
  Eigen::VectorXd phasePercent;
  /// Key-frame synchronised per-stride statistics; dimensions in posture order, phase grid s = i / U.
  std::vector<analysis::StrideComparison::Dimension> dimensions;
  std::vector<analysis::StrideComparison::Limb> ranking;
  std::vector<analysis::StrideComparison::Limb> rankingByOffset, rankingByShape;
  analysis::StrideComparison::Inference inference;
  /// dimensions' curves on 0..100 % in 101 samples (curves.csv), same order as dimensions.
  std::vector<PercentCurves> percentCurves;
  std::vector<Alignment> alignments;  ///< keyframe, linear, dtw
  double alpha = 0.05;
  /// Hip, knee, ankle and pelvis angles over the synchronised cycle (its own block).
  ClinicalComparison clinical;
};

}  // namespace aspace::report
