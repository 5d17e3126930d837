// Real-data tests of the aSpace model: CMU subjects 7 and 35 (all their walks in data/amc/cmu)
// as the training set, CMU subject 2 as a walker the model has not seen.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "analysis/CmuStrides.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/CurveBand.h"
#include "aspace/analysis/DtwAligner.h"
#include "aspace/analysis/LinearTimeNormaliser.h"
#include "aspace/analysis/StrideComparison.h"
#include "aspace/analysis/StrideManifold.h"
#include "aspace/model/ModelFile.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

namespace {
const std::vector<std::string> kSubject7 = {"07_01.amc", "07_02.amc", "07_03.amc", "07_04.amc", "07_05.amc", "07_06.amc",
                                            "07_07.amc", "07_08.amc", "07_09.amc", "07_10.amc", "07_11.amc"};
const std::vector<std::string> kSubject35 = {"35_01.amc", "35_02.amc", "35_03.amc", "35_04.amc", "35_05.amc",
                                             "35_06.amc", "35_07.amc", "35_08.amc", "35_09.amc", "35_10.amc",
                                             "35_11.amc", "35_12.amc", "35_15.amc", "35_16.amc"};

std::vector<Stride> stridesOf(const std::vector<std::string>& files) {
  std::vector<Stride> out;
  for (const auto& f : files) {
    auto s = aspace::testing::cmuStrides(f);
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}
const std::vector<Stride>& training() {
  static const std::vector<Stride> strides = [] {
    auto a = stridesOf(kSubject7), b = stridesOf(kSubject35);
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }();
  return strides;
}
ActionModel train(const std::vector<Stride>& strides) {
  ActionModelTrainer::Options options;
  options.variant = "full-body-37";
  options.dimensionNames = aspace::testing::fullBodyNames();
  ActionModelTrainer trainer(options);
  trainer.compute(strides);
  EXPECT_EQ(trainer.info(), ActionModelTrainer::Status::Ok) << trainer.message();
  return trainer.model();
}
const ActionModel& model() {
  static const ActionModel m = train(training());
  return m;
}
double cyclicGap(double a, double b) {
  double g = std::abs(a - b);
  g -= std::floor(g);
  return std::min(g, 1.0 - g);
}
Stride playAt(const Stride& s, double speed) {
  StrideManifold g;
  g.compute(s.postures, s.valid);
  const int F = static_cast<int>(std::lround((s.frameCount() - 1) / speed)) + 1;
  Stride out;
  out.source = s.source;
  out.postures.resize(F, s.postures.cols());
  for (int f = 0; f < F; ++f) out.postures.row(f) = g.spline()(f / double(F - 1)).transpose();
  return out;
}
Synchroniser synchronise(const ActionModel& m, const ASpace& a, const Stride& s) {
  StrideManifold g;
  g.compute(a.projectRows(s.postures), s.valid);
  Synchroniser sync(m.synchronisationReference());
  sync.compute(g.spline());
  return sync;
}
}  // namespace

// Golden figures of the current pipeline (body model, 30 Hz resampling, strides from the refined
// Zeni detector, trainer). They change only when one of those changes on purpose: then re-pin them.
TEST(CmuModel, GoldenFigures) {
  const ActionModel& m = model();
  EXPECT_EQ(m.stridesUsed, 43);
  EXPECT_TRUE(m.skipped.empty());
  EXPECT_EQ(m.files.size(), kSubject7.size() + kSubject35.size());
  EXPECT_EQ(m.dimension(), 37);
  EXPECT_EQ(m.m, 7);
  EXPECT_NEAR(m.aspace().explainedVariance(), 0.9512592433, 1e-9);
  ASSERT_EQ(m.keyFrameCount(), 6);
  const double p[6] = {0.0195161055, 0.1424870344, 0.2890835067, 0.4593606412, 0.6642071881, 0.8261651042};
  const double s[6] = {0.0, 0.1581944077, 0.3328904026, 0.4841047403, 0.6637463778, 0.8573265502};
  const double percent[6] = {1.4655887145, 14.8849857517, 28.5335081851, 45.5701256216, 66.1351939794, 82.5518451781};
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(m.keyFrames[k].p, p[k], 1e-8) << k;
    EXPECT_NEAR(m.keyFrames[k].arc, s[k], 1e-8) << k;
    EXPECT_NEAR(m.keyFrames[k].gaitCyclePercent, percent[k], 1e-6) << k;
  }
}

TEST(CmuModel, KeyFramesInvariantToPlaybackSpeed) {
  for (double speed : {0.8, 1.2}) {
    std::vector<Stride> changed;
    for (const Stride& st : training()) changed.push_back(playAt(st, speed));
    const ActionModel other = train(changed);
    ASSERT_EQ(other.keyFrameCount(), model().keyFrameCount()) << speed;
    double worstP = 0.0, worstArc = 0.0;
    for (int k = 0; k < other.keyFrameCount(); ++k) {
      worstP = std::max(worstP, cyclicGap(other.keyFrames[k].p, model().keyFrames[k].p));
      worstArc = std::max(worstArc, std::abs(other.keyFrames[k].arc - model().keyFrames[k].arc));
    }
    std::cout << "speed " << speed << ": worst key-frame shift p " << worstP << ", arc " << worstArc << "\n";
    // Tolerances: 0.01 of the cycle in p (a third of a 30 Hz frame of a 1.1 s stride); 0.02 in s,
    // which accumulates the small moves of every key-frame's coordinates along the p-action.
    // (Replaying at 1.2x leaves ~28 frames per stride: the refitted splines lose some detail.)
    EXPECT_LT(worstP, 0.01) << speed;
    EXPECT_LT(worstArc, 0.02) << speed;
  }
}

TEST(CmuModel, KeyFramesInvariantToTrainingOrder) {
  std::vector<Stride> reversed(training().rbegin(), training().rend());
  const ActionModel other = train(reversed);
  ASSERT_EQ(other.keyFrameCount(), model().keyFrameCount());
  for (int k = 0; k < other.keyFrameCount(); ++k) {
    EXPECT_NEAR(other.keyFrames[k].p, model().keyFrames[k].p, 1e-9);
    EXPECT_NEAR(other.keyFrames[k].arc, model().keyFrames[k].arc, 1e-9);
  }
}

TEST(CmuModel, UnseenWalkerSynchronisesWithoutCollapsingKeyFrames) {
  const ASpace a = model().aspace();
  int strides = 0;
  for (const char* f : {"02_01.amc", "02_02.amc"})
    for (const Stride& s : aspace::testing::cmuStrides(f)) {
      const Synchroniser sync = synchronise(model(), a, s);
      ASSERT_EQ(sync.info(), Synchroniser::Status::Ok) << f;
      ++strides;
      // Every key-frame on its own frame: consecutive matches at least one frame apart.
      const Eigen::VectorXd frames = sync.keyFramePhases() * (s.frameCount() - 1);
      const int K = static_cast<int>(frames.size());
      for (int k = 0; k < K; ++k) {
        double gap = frames((k + 1) % K) - frames(k);
        if (gap < 0) gap += s.frameCount() - 1;
        EXPECT_GE(gap, 1.0) << f << " key-frame " << k;
      }
    }
  EXPECT_EQ(strides, 3);
}

TEST(CmuModel, ResidualPhaseVarianceByAlignmentMethod) {
  const ASpace a = model().aspace();
  std::vector<Eigen::MatrixXd> linear, dtw, synced;
  LinearTimeNormaliser lin;
  for (const Stride& s : training()) {
    ASSERT_EQ(lin.compute(a.projectRows(s.postures), s.valid).info(), LinearTimeNormaliser::Status::Ok);
    linear.push_back(lin.samples());
  }
  CurveBand linearBand, dtwBand, syncBand;
  linearBand.compute(linear);
  DtwAligner aligner({0.1});
  for (const auto& c : linear) dtw.push_back(aligner.compute(linearBand.mean(), c, a.inverseEigenvalues()).aligned());
  for (const Stride& s : training()) synced.push_back(synchronise(model(), a, s).samples());
  dtwBand.compute(dtw);
  syncBand.compute(synced);
  std::cout << "CMU 7+35 residual phase variance (aSpace units): linear " << linearBand.residualVariance()
            << " dtw " << dtwBand.residualVariance() << " key-frame " << syncBand.residualVariance() << "\n";
  EXPECT_NEAR(linearBand.residualVariance(), 0.2127820224, 1e-8);
  EXPECT_LT(syncBand.residualVariance(), linearBand.residualVariance());
  EXPECT_LT(dtwBand.residualVariance(), linearBand.residualVariance());
}

TEST(CmuModel, CompareSubject7WithSubject35) {
  const ASpace a = model().aspace();
  auto curves = [&](const std::vector<std::string>& files) {
    std::vector<Eigen::MatrixXd> out;
    for (const Stride& s : stridesOf(files)) out.push_back(a.backProjectRows(synchronise(model(), a, s).samples()));
    return out;
  };
  const auto names = aspace::testing::fullBodyNames();
  StrideComparison::Options options;
  for (const auto& n : names) {
    options.angular.push_back(n != "u");
    options.limbs.push_back(n.substr(0, n.find('.')));
  }
  StrideComparison cmp(options);
  ASSERT_EQ(cmp.compute(curves(kSubject7), curves(kSubject35), names).info(), StrideComparison::Status::Ok);
  std::cout << "limbs by RMS difference (deg), subject 7 vs 35:";
  for (const auto& l : cmp.limbRanking()) std::cout << " " << l.name << " " << l.rmsDifference << " (" << l.significantShare << ")";
  std::cout << "\n";
  ASSERT_EQ(cmp.limbRanking().size(), 13u);  // u + 12 limbs
  for (size_t i = 1; i < cmp.limbRanking().size(); ++i)
    EXPECT_GE(cmp.limbRanking()[i - 1].rmsDifference, cmp.limbRanking()[i].rmsDifference);
}

TEST(CmuModel, ModelFileRoundTripOfTheRealModel) {
  const std::string path = ::testing::TempDir() + "/cmu_7_35.aspm";
  aspace::model::ModelFile::save(model(), path);
  const ActionModel back = aspace::model::ModelFile::load(path);
  EXPECT_EQ(aspace::model::ModelFile::encode(back), aspace::model::ModelFile::encode(model()));
  EXPECT_EQ(std::memcmp(back.eigenvectors.data(), model().eigenvectors.data(), sizeof(double) * 37 * 37), 0);
  EXPECT_EQ(back.dimensionNames[16], "right_thigh.elevation");
}

TEST(CmuModel, PerformersOwnPActionSynchronisesToTheReference) {
  // Eqs. 16-18: subject 2's own mean manifold, key-frames and p-action in the reference aSpace,
  // then the p-action (a closed curve) synchronised to the reference key-frames.
  ActionModelTrainer::Options options;
  options.fixedSpace = model().aspace();
  options.keyFrames.minKeyFrames = 2;
  ActionModelTrainer performer(options);
  auto strides = aspace::testing::cmuStrides("02_01.amc");
  const auto more = aspace::testing::cmuStrides("02_02.amc");
  strides.insert(strides.end(), more.begin(), more.end());
  performer.compute(strides);
  ASSERT_EQ(performer.info(), ActionModelTrainer::Status::Ok) << performer.message();
  EXPECT_EQ(performer.model().m, model().m);
  EXPECT_EQ(performer.model().eigenvectors, model().eigenvectors);
  const PAction own = performer.model().pAction();
  ASSERT_EQ(own.info(), PAction::Status::Ok);
  Synchroniser sync(model().synchronisationReference());
  ASSERT_EQ(sync.compute(own.curve()).info(), Synchroniser::Status::Ok);
  // The performer's curve, synchronised: reference key-frame k at s_k, a finite 100 x m curve.
  EXPECT_EQ(sync.samples().rows(), 100);
  EXPECT_TRUE(sync.samples().allFinite());
  for (int k = 0; k < model().keyFrameCount(); ++k)
    EXPECT_LT(cyclicGap(sync.warp(sync.keyFramePhases()(k)), model().keyFrames[k].arc), 1e-9);
  // Its 4 key-frames make a coarser curve than the reference's 6: matches may come close, but
  // never closer than the synchroniser's minimum separation (0.02 of the cycle).
  const Eigen::VectorXd& phi = sync.keyFramePhases();
  for (int k = 0; k < phi.size(); ++k) {
    double gap = phi((k + 1) % phi.size()) - phi(k);
    if (gap < 0) gap += 1.0;
    EXPECT_GE(gap, 0.02 - 1.0 / 120.0) << k;  // less at most the sub-sample refinement
  }
  std::cout << "subject 2 own key-frames: " << performer.model().keyFrameCount() << ", matched phases "
            << sync.keyFramePhases().transpose() << "\n";
  // A fixed aSpace of the wrong dimension is a clear failure.
  ActionModelTrainer::Options wrong;
  wrong.fixedSpace = model().aspace();
  ActionModelTrainer bad(wrong);
  std::vector<Stride> narrow = strides;
  for (auto& s : narrow) s.postures.conservativeResize(Eigen::NoChange, 16);
  bad.compute(narrow);
  EXPECT_EQ(bad.info(), ActionModelTrainer::Status::PcaFailed);
  EXPECT_EQ(bad.message(), "fixed aSpace unusable (dimension 37, expected 16)");
}

TEST(CmuModel, SameComparisonUnderLinearAndDtwAlignment) {
  // docs/method.md §8: the 7-vs-35 comparison under the three alignments, so the effect of key-frame
  // synchronisation is measured. Curves are in posture space (back-projected aSpace coordinates).
  const ASpace a = model().aspace();
  const auto names = aspace::testing::fullBodyNames();
  StrideComparison::Options options;
  for (const auto& n : names) {
    options.angular.push_back(n != "u");
    options.limbs.push_back(n.substr(0, n.find('.')));
  }
  const auto strides7 = stridesOf(kSubject7), strides35 = stridesOf(kSubject35);
  auto linearCurves = [&](const std::vector<Stride>& strides) {
    std::vector<Eigen::MatrixXd> out;
    LinearTimeNormaliser lin;
    for (const Stride& s : strides) out.push_back(a.backProjectRows(lin.compute(a.projectRows(s.postures), s.valid).samples()));
    return out;
  };
  const auto lin7 = linearCurves(strides7), lin35 = linearCurves(strides35);
  std::vector<Eigen::MatrixXd> pooled(lin7);
  pooled.insert(pooled.end(), lin35.begin(), lin35.end());
  CurveBand meanStride;
  ASSERT_EQ(meanStride.compute(pooled).info(), CurveBand::Status::Ok);
  // DTW in aSpace coordinates (whitened), against the pooled mean stride; then back-projected.
  const Eigen::MatrixXd meanY = a.projectRows(meanStride.mean());
  auto dtwCurves = [&](const std::vector<Eigen::MatrixXd>& linear) {
    std::vector<Eigen::MatrixXd> out;
    DtwAligner dtw({0.1});
    for (const auto& c : linear) out.push_back(a.backProjectRows(dtw.compute(meanY, a.projectRows(c), a.inverseEigenvalues()).aligned()));
    return out;
  };
  auto syncCurves = [&](const std::vector<Stride>& strides) {
    std::vector<Eigen::MatrixXd> out;
    for (const Stride& s : strides) out.push_back(a.backProjectRows(synchronise(model(), a, s).samples()));
    return out;
  };
  struct Method { const char* name; std::vector<Eigen::MatrixXd> A, B; };
  const Method methods[] = {{"linear", lin7, lin35},
                            {"dtw", dtwCurves(lin7), dtwCurves(lin35)},
                            {"key-frame", syncCurves(strides7), syncCurves(strides35)}};
  for (const Method& m : methods) {
    StrideComparison cmp(options);
    ASSERT_EQ(cmp.compute(m.A, m.B, names).info(), StrideComparison::Status::Ok) << m.name;
    CurveBand bandA, bandB;
    bandA.compute(m.A);
    bandB.compute(m.B);
    double share = 0.0;
    for (const auto& d : cmp.dimensions()) share += d.significantShare / cmp.dimensions().size();
    std::cout << m.name << ": within-subject residual variance (rad^2) 7: " << bandA.residualVariance()
              << " 35: " << bandB.residualVariance() << "; mean significant share " << share << "; top limbs";
    for (int i = 0; i < 4; ++i)
      std::cout << " " << cmp.limbRanking()[i].name << " " << cmp.limbRanking()[i].rmsDifference;
    std::cout << "\n";
    // Every method sees the arms (not the thighs) as the largest difference.
    EXPECT_NE(cmp.limbRanking()[0].name.find("arm"), std::string::npos) << m.name;
  }
}

TEST(CmuModel, TimingPriorKeepsSlowWalksInPhase) {
  // Without a prior, the slow walks 07_04 / 07_05 match key-frame 0 near the foot strike (p ≈ 0.99
  // instead of ≈ 0.07-0.13). A timing prior toward each key-frame's training % of cycle fixes that.
  // In-sample measurement (subject 7 is in the training set): see docs/aspace-model.md.
  const ASpace a = model().aspace();
  const auto strides7 = stridesOf(kSubject7);
  double varianceWithout = 0.0, firstWithout = 0.0;
  for (double weight : {0.0, 100.0, 1000.0, 10000.0}) {
    Synchroniser sync(model().synchronisationReference(), {0, 100, 0.02, weight});
    std::vector<Eigen::MatrixXd> curves;
    double worstFirst = 0.0;
    for (const Stride& s : strides7) {
      StrideManifold g;
      g.compute(a.projectRows(s.postures), s.valid);
      ASSERT_EQ(sync.compute(g.spline()).info(), Synchroniser::Status::Ok);
      curves.push_back(a.backProjectRows(sync.samples()));
      worstFirst = std::max(worstFirst, cyclicGap(sync.keyFramePhases()(0), model().keyFrames[0].gaitCyclePercent / 100));
    }
    CurveBand band;
    band.compute(curves);
    std::cout << "timing weight " << weight << ": subject 7 residual variance " << band.residualVariance()
              << ", worst key-frame 0 distance from its training phase " << worstFirst << "\n";
    if (weight == 0.0) {
      varianceWithout = band.residualVariance();
      firstWithout = worstFirst;
      EXPECT_GT(worstFirst, 0.05);
    } else {
      EXPECT_LT(band.residualVariance(), varianceWithout) << weight;
      EXPECT_LE(worstFirst, firstWithout + 1e-12) << weight;
    }
  }
  auto bad = model().synchronisationReference();
  bad.phases.resize(0);
  EXPECT_EQ(Synchroniser(bad, {0, 100, 0.02, 100.0}).compute(CubicSpline()).info(), Synchroniser::Status::InvalidReference);
}
}  // namespace ASPACE_TEST_FILE
