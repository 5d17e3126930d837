// `aspace compare` on real recordings: a walker against himself (strides split in two halves)
// differs far less than two walkers; swapping A and B mirrors every difference; strides that
// cannot be synchronised are reported with the reason; the outputs' fields and shapes.
#include <gtest/gtest.h>

#include <iomanip>
#include <nlohmann/json.hpp>

#include "CliFixtures.h"
#include "ComparisonJob.h"
#include "aspace/report/ReportWriter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::testing;

namespace {

#define GOLDEN_HELD_OUT_NO_PRIOR 0.067060533400950945
#define GOLDEN_HELD_OUT_PRIOR 0.040866707843589228
#define GOLDEN_HELD_OUT_LINEAR 0.046368763624107141
#define GOLDEN_RIGHT_ARM_RMS 12.157120795874418
#define GOLDEN_RIGHT_ARM_SHAPE 3.6037243783952313
#define GOLDEN_SHOULDER_SHAPE 1.0188250728915444
#define GOLDEN_OFFSET_SHARE 0.61865094003217824
#define GOLDEN_C3D_SUBJECT "D123"

const cli::TrialStrides& strides7() {
  static const cli::TrialStrides s = cli::collectStrides(subject7(), {});
  return s;
}
const cli::TrialStrides& strides35() {
  static const cli::TrialStrides s = cli::collectStrides(subject35(), {});
  return s;
}

cli::PerformerStrides performer(const std::string& label, const std::vector<analysis::Stride>& strides) {
  cli::PerformerStrides p;
  p.label = label;
  p.strides = strides;
  return p;
}

double meanLimbRms(const report::ComparisonResult& r) {
  double sum = 0.0;
  int n = 0;
  for (const auto& l : r.ranking)
    if (l.name != "u") { sum += l.rmsDifference; ++n; }
  return sum / n;
}

double meanShare(const report::ComparisonResult& r) {
  double sum = 0.0;
  for (const auto& d : r.dimensions) sum += d.significantShare;
  return sum / r.dimensions.size();
}

const report::ComparisonResult& sevenVersus35() {
  static const report::ComparisonResult r = cli::compareStrides(
      cmuTraining().model, performer("07", strides7().strides), performer("35", strides35().strides));
  return r;
}

}  // namespace

TEST(CompareJob, WalkerAgainstHimselfDiffersFarLessThanTwoWalkers) {
  // Subject 35 split in two halves by alternate strides (each half spans all his trials).
  std::vector<analysis::Stride> odd, even;
  for (size_t i = 0; i < strides35().strides.size(); ++i) (i % 2 ? odd : even).push_back(strides35().strides[i]);
  const report::ComparisonResult self = cli::compareStrides(cmuTraining().model, performer("35 even", even), performer("35 odd", odd));
  const report::ComparisonResult& other = sevenVersus35();
  std::cout << "mean limb RMS difference (deg): 35 vs 35 " << meanLimbRms(self) << ", 07 vs 35 " << meanLimbRms(other)
            << "; mean share significant " << meanShare(self) << " vs " << meanShare(other) << "\n";
  EXPECT_LT(meanLimbRms(self), 0.33 * meanLimbRms(other));
  EXPECT_LT(meanShare(self), 0.25 * meanShare(other));
  // Every limb: the self-comparison stays below the between-walker difference of that limb.
  for (const auto& l : self.ranking) {
    const auto it = std::find_if(other.ranking.begin(), other.ranking.end(), [&](const auto& o) { return o.name == l.name; });
    ASSERT_NE(it, other.ranking.end());
    if (l.name != "u") {
      EXPECT_LT(l.rmsDifference, it->rmsDifference) << l.name;
    }
  }
}

TEST(CompareJob, SwappingPerformersMirrorsTheDifferences) {
  const report::ComparisonResult& ab = sevenVersus35();
  const report::ComparisonResult ba = cli::compareStrides(
      cmuTraining().model, performer("35", strides35().strides), performer("07", strides7().strides));
  ASSERT_EQ(ab.dimensions.size(), ba.dimensions.size());
  for (size_t i = 0; i < ab.dimensions.size(); ++i) {
    const auto &x = ab.dimensions[i], &y = ba.dimensions[i];
    EXPECT_LT((x.difference + y.difference).cwiseAbs().maxCoeff(), 1e-9) << x.name;
    EXPECT_NEAR(x.rmsDifference, y.rmsDifference, 1e-9) << x.name;
    EXPECT_NEAR(x.rangeA, y.rangeB, 1e-12) << x.name;
    EXPECT_NEAR(x.significantShare, y.significantShare, 1e-12) << x.name;
  }
  for (size_t i = 0; i < ab.ranking.size(); ++i) EXPECT_EQ(ab.ranking[i].name, ba.ranking[i].name);
  for (size_t k = 0; k < ab.alignments.size(); ++k) {
    EXPECT_NEAR(ab.alignments[k].residualVarianceA, ba.alignments[k].residualVarianceB, 1e-12);
    EXPECT_NEAR(ab.alignments[k].residualVarianceB, ba.alignments[k].residualVarianceA, 1e-12);
  }
}

TEST(CompareJob, UnsynchronisableStridesAreReportedNotDropped) {
  std::vector<analysis::Stride> a = strides7().strides;
  const size_t real = a.size();
  // A walker frozen in one posture: its curve has no length, no key-frame can be matched.
  analysis::Stride frozen = a[0];
  for (int f = 1; f < frozen.frameCount(); ++f) frozen.postures.row(f) = frozen.postures.row(0);
  frozen.source = "frozen.amc";
  // A stride whose closing foot strike was lost (occluded): its cycle has no end.
  analysis::Stride open = a[1];
  open.valid(open.frameCount() - 1) = false;
  open.source = "occluded.amc";
  a.push_back(frozen);
  a.push_back(open);
  const report::ComparisonResult r = cli::compareStrides(cmuTraining().model, performer("07", a), performer("35", strides35().strides));
  EXPECT_EQ(r.a.stridesFound, static_cast<int>(real) + 2);
  EXPECT_EQ(r.a.stridesSynchronised, static_cast<int>(real));
  ASSERT_EQ(r.a.skipped.size(), 2u);
  EXPECT_EQ(r.a.skipped[0].file, "frozen.amc stride " + std::to_string(real));
  EXPECT_NE(r.a.skipped[0].reason.find("no key-frame correspondence"), std::string::npos) << r.a.skipped[0].reason;
  EXPECT_EQ(r.a.skipped[1].file, "occluded.amc stride " + std::to_string(real + 1));
  EXPECT_EQ(r.a.skipped[1].reason, "a foot-strike frame (first or last) is invalid");
  // A performer with nothing synchronisable is an error naming him and the reason.
  try {
    cli::compareStrides(cmuTraining().model, performer("statue", {frozen, frozen}), performer("35", strides35().strides));
    FAIL() << "expected JobError";
  } catch (const cli::JobError& e) {
    EXPECT_NE(std::string(e.what()).find("performer statue: 0 of 2 strides synchronise to the model, expected at least 1"),
              std::string::npos) << e.what();
  }
}

TEST(CompareJob, CmuSevenVersusThirtyFiveFigures) {
  const report::ComparisonResult& r = sevenVersus35();
  EXPECT_EQ(r.a.stridesSynchronised, static_cast<int>(strides7().strides.size()));
  EXPECT_EQ(r.b.stridesSynchronised, static_cast<int>(strides35().strides.size()));
  ASSERT_EQ(r.alignments.size(), 3u);
  std::cout << "07 vs 35 ranking:";
  for (const auto& l : r.ranking) std::cout << " " << l.name << " " << l.rmsDifference;
  std::cout << "\nresidual phase variance:";
  for (const auto& a : r.alignments) std::cout << " " << a.method << " " << a.residualVarianceA << "/" << a.residualVarianceB;
  std::cout << "\n";
  // Ranking by descending RMS; the arms and forearms (upper body) differ most, as in the paper.
  for (size_t i = 1; i < r.ranking.size(); ++i) EXPECT_GE(r.ranking[i - 1].rmsDifference, r.ranking[i].rmsDifference);
  EXPECT_NE(r.ranking[0].name.find("arm"), std::string::npos) << r.ranking[0].name;
  // Each performer's own p-action (Eqs. 16-17) is built and synchronised: 100 x m, finite.
  for (const auto* p : {&r.a, &r.b}) {
    EXPECT_EQ(p->ownPAction.rows(), 100) << p->label << ": " << p->ownPActionNote;
    EXPECT_EQ(p->ownPActionPosture.cols(), 37) << p->label;
    EXPECT_TRUE(p->ownPActionPosture.allFinite()) << p->label;
  }
}

TEST(CompareJob, LabWalkersOfDifferentMarkerSetsInALowerBodyModel) {
  // Lab C3D/TRC walkers: plug-in-gait, helen-hayes, opensim and CMU skeletons pooled. Some fill
  // only the lower body, so the default variant is lower-body-16; unusable files are reported.
  const std::string c3d = std::string(ASPACE_DATA_DIR) + "/c3d/";
  const std::vector<std::string> files = {
      c3d + "c3d.org/sample00_MotionAnalysisCorporation/Walk1.c3d", c3d + "c3d.org/sample11/evart.c3d",
      c3d + "c3d.org/sample06/MACsample.c3d", c3d + "c3d.org/sample06/newwalk.c3d", c3d + "c3d.org/sample03/gait-pig.c3d",
      c3d + "btk/Gait.c3d", c3d + "btk/PiG_Motion-FlatFoot-Full.c3d", c3d + "btk/FunctionalWalk.c3d",
      c3d + "c3d.org/sample23/Vicon_analysis.c3d", c3d + "opensim/walking2.c3d",
      std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc", cmu("02_01.amc")};
  const cli::TrainingResult t = cli::trainFromFiles(files, {});
  EXPECT_EQ(t.model.variant, "lower-body-16");
  EXPECT_EQ(t.model.markerSets.size(), 6u);
  EXPECT_EQ(t.model.stridesUsed, 17);
  EXPECT_EQ(t.model.m, 7);
  EXPECT_EQ(t.model.keyFrameCount(), 5);
  ASSERT_EQ(t.trials.size(), files.size());
  // MACsample: knee and ankle markers labelled but never sampled; helen-hayes places them from the
  // thigh and shank wands (docs/body-model.md, approximations), so it gives its stride.
  EXPECT_TRUE(t.trials[2].usable) << t.trials[2].error;
  EXPECT_EQ(t.trials[2].markerSet, "helen-hayes");
  EXPECT_EQ(t.trials[2].strides, 1);
  EXPECT_EQ(t.trials[6].markerSet, "plug-in-gait");
  EXPECT_EQ(t.trials[6].strideSource, "events");

  const report::ComparisonResult r = cli::compareWalkers(t.model, {files[8]}, {files[6]}, {"sample23", "btk"}, "");
  EXPECT_EQ(r.dimensions.size(), 16u);
  EXPECT_EQ(r.ranking.size(), 6u);  // u + 5 lower limbs
  // Strides whose foot-strike frame has no posture are left out with that reason, not dropped silently.
  EXPECT_EQ(r.a.stridesFound, 4);
  EXPECT_EQ(r.a.stridesSynchronised + static_cast<int>(r.a.skipped.size()), 4);
  for (const auto& s : r.a.skipped) EXPECT_EQ(s.reason, "a foot-strike frame (first or last) is invalid");
}

TEST(CompareJob, TimingPriorCalibratedByLeavingAWalkerOut) {
  // Model of subject 35 alone; subject 07 is the walker it has never seen (performer A). Without the
  // timing prior, key-frame matching on aSpace distance alone leaves more residual phase variance in
  // the held-out walker than plain linear time normalisation; with the calibrated prior (the default,
  // 3000) it leaves less (docs/comparison.md has the sweep, both directions).
  cli::TrainingOptions train;
  train.variant = "full";
  const analysis::ActionModel model35 = cli::trainFromFiles(subject35(), train).model;
  cli::ComparisonOptions none;
  none.timingWeight = 0;
  const auto a = performer("07", strides7().strides), b = performer("35", strides35().strides);
  const report::ComparisonResult without = cli::compareStrides(model35, a, b, none);
  const report::ComparisonResult with = cli::compareStrides(model35, a, b);
  ASSERT_EQ(with.alignments[0].method, "keyframe");
  ASSERT_EQ(with.alignments[1].method, "linear");
  const double linear = with.alignments[1].residualVarianceA;
  EXPECT_NEAR(linear, without.alignments[1].residualVarianceA, 1e-12);  // the baseline has no prior
  EXPECT_GT(without.alignments[0].residualVarianceA, linear);
  EXPECT_LT(with.alignments[0].residualVarianceA, linear);
  EXPECT_NEAR(without.alignments[0].residualVarianceA, GOLDEN_HELD_OUT_NO_PRIOR, 1e-6);
  EXPECT_NEAR(with.alignments[0].residualVarianceA, GOLDEN_HELD_OUT_PRIOR, 1e-6);
  EXPECT_NEAR(linear, GOLDEN_HELD_OUT_LINEAR, 1e-6);
}

// Issue 18: the 7-vs-35 difference split into offset and shape. The upper body leads on RMS only by
// its constant offsets; without them the lower body differs more (docs/comparison.md).
TEST(CompareJob, OffsetAndShapeOfSevenVersus35) {
  const report::ComparisonResult& r = sevenVersus35();
  ASSERT_TRUE(r.inference.computed) << r.inference.reason;
  EXPECT_EQ(r.inference.trialsA, 11);
  EXPECT_EQ(r.inference.trialsB, 14);
  EXPECT_EQ(r.inference.permutations, 2000);
  auto limb = [&](const std::string& name) {
    const auto it = std::find_if(r.ranking.begin(), r.ranking.end(), [&](const auto& l) { return l.name == name; });
    EXPECT_NE(it, r.ranking.end()) << name;
    return *it;
  };
  std::cout << std::setprecision(17) << "right arm " << limb("right_arm").rmsDifference << " / " << limb("right_arm").offset << " / "
            << limb("right_arm").shapeRms << "; shoulder " << limb("shoulder").rmsDifference << " / " << limb("shoulder").offset
            << " / " << limb("shoulder").shapeRms << "\n";
  EXPECT_NEAR(limb("right_arm").rmsDifference, GOLDEN_RIGHT_ARM_RMS, 1e-6);
  EXPECT_NEAR(limb("right_arm").shapeRms, GOLDEN_RIGHT_ARM_SHAPE, 1e-6);
  EXPECT_NEAR(limb("shoulder").shapeRms, GOLDEN_SHOULDER_SHAPE, 1e-6);
  double off2 = 0, rms2 = 0, upperShape2 = 0, lowerShape2 = 0, upperRms2 = 0, lowerRms2 = 0;
  int upper = 0, lower = 0;
  for (const auto& d : r.dimensions) {
    if (!d.angular) continue;
    EXPECT_NEAR(d.rmsDifference * d.rmsDifference, d.offset * d.offset + d.shapeRms * d.shapeRms, 1e-9) << d.name;
    // Trial-bootstrap intervals bracket the point estimates of offset.
    EXPECT_LE(d.offsetInterval.low, d.offset + 1e-9) << d.name;
    EXPECT_GE(d.offsetInterval.high, d.offset - 1e-9) << d.name;
    off2 += d.offset * d.offset;
    rms2 += d.rmsDifference * d.rmsDifference;
    const bool isLower = d.limb == "hip" || d.limb.find("thigh") != std::string::npos || d.limb.find("_leg") != std::string::npos;
    (isLower ? lowerShape2 : upperShape2) += d.shapeRms * d.shapeRms;
    (isLower ? lowerRms2 : upperRms2) += d.rmsDifference * d.rmsDifference;
    ++(isLower ? lower : upper);
  }
  EXPECT_EQ(upper, 21);
  EXPECT_EQ(lower, 15);
  EXPECT_NEAR(off2 / rms2, GOLDEN_OFFSET_SHARE, 1e-6);
  EXPECT_GT(upperRms2 / upper, lowerRms2 / lower);      // RMS: the upper body leads...
  EXPECT_LT(upperShape2 / upper, lowerShape2 / lower);  // ...shape: the lower body differs more
  EXPECT_EQ(r.rankingByShape.front().name, "right_leg");
  EXPECT_EQ(r.rankingByOffset.front().name, "right_forearm");
}
// Who walked which file (issue 18): the explicit option, else the recording's subject, else the CMU
// file-name rule; nothing else guesses.
TEST(CompareJob, WalkerOfATrialFromOptionSubjectOrCmuName) {
  std::string source;
  EXPECT_EQ(cli::walkerOfTrial(cmu("07_01.amc"), "", {}, source), "cmu-07");
  EXPECT_EQ(source, "cmu file name");
  EXPECT_EQ(cli::walkerOfTrial("data/bvh/cmu/131_01.bvh", "", {}, source), "cmu-131");
  EXPECT_EQ(cli::walkerOfTrial("walk/07_01_x.amc", "", {}, source), "");
  EXPECT_EQ(source, "");
  EXPECT_EQ(cli::walkerOfTrial("Walk1.c3d", "", {}, source), "");
  EXPECT_EQ(cli::walkerOfTrial("07_01.amc.bak", "", {}, source), "");
  EXPECT_EQ(cli::walkerOfTrial(cmu("07_01.amc"), "  Bob ", {}, source), "Bob");
  EXPECT_EQ(source, "subject");
  EXPECT_EQ(cli::walkerOfTrial(cmu("07_01.amc"), "Bob", {{cmu("07_01.amc"), "Alice"}}, source), "Alice");
  EXPECT_EQ(source, "option");
  // A real C3D names its subject (SUBJECTS:NAMES), and collectStrides carries it to every stride.
  const std::string c3d = std::string(ASPACE_DATA_DIR) + "/c3d/c3d.org/sample23/Vicon_analysis.c3d";
  const cli::TrialStrides t = cli::collectStrides({c3d}, {});
  ASSERT_EQ(t.trials.size(), 1u);
  std::cout << "walker of " << c3d << ": '" << t.trials[0].walker << "' (" << t.trials[0].walkerSource << ")\n";
  EXPECT_EQ(t.walkers.size(), t.strides.size());
  for (const auto& w : t.walkers) EXPECT_EQ(w, t.trials[0].walker);
  EXPECT_EQ(t.trials[0].walker, GOLDEN_C3D_SUBJECT);
  EXPECT_EQ(t.trials[0].walkerSource, "subject");
}

// A performer whose trials come from several walkers is compared with its walkers as the units
// (clusters of trials): CMU 02 (2 trials), 07 (3) and 35 (3) pooled as A against 07's other 8 trials.
TEST(CompareJob, WalkersAreTheUnitsWhenAPerformerHoldsSeveral) {
  std::vector<std::string> filesA = {cmu("02_01.amc"), cmu("02_02.amc")};
  for (int i = 1; i <= 3; ++i) filesA.push_back(cmu("07_0" + std::to_string(i) + ".amc"));
  for (int i = 1; i <= 3; ++i) filesA.push_back(cmu("35_0" + std::to_string(i) + ".amc"));
  std::vector<std::string> filesB;
  for (int i = 4; i <= 11; ++i) filesB.push_back(cmu((i < 10 ? "07_0" : "07_") + std::to_string(i) + ".amc"));
  const cli::TrialStrides a = cli::collectStrides(filesA, {}), b = cli::collectStrides(filesB, {});
  auto side = [](const std::string& label, const cli::TrialStrides& t) {
    cli::PerformerStrides p = performer(label, t.strides);
    p.walkers = t.walkers;
    p.walkerSources = t.walkerSources;
    return p;
  };
  const report::ComparisonResult r = cli::compareStrides(cmuTraining().model, side("three", a), side("07 rest", b));
  EXPECT_EQ(r.a.unit, "walker");
  EXPECT_EQ(r.a.units, 3);
  EXPECT_EQ(r.a.trials, 8);
  ASSERT_EQ(r.a.walkers.size(), 3u);
  EXPECT_EQ(r.a.walkers[0].name, "cmu-02");
  EXPECT_EQ(r.a.walkers[0].trials, 2);
  EXPECT_EQ(r.a.walkers[1].name, "cmu-07");
  EXPECT_EQ(r.a.walkers[1].trials, 3);
  EXPECT_EQ(r.a.walkers[2].name, "cmu-35");
  EXPECT_EQ(r.a.walkers[2].source, "cmu file name");
  EXPECT_EQ(r.b.unit, "trial");  // one walker: his trials are the units
  EXPECT_EQ(r.b.units, 8);
  ASSERT_TRUE(r.inference.computed) << r.inference.reason;
  EXPECT_EQ(r.inference.trialsA, 3);  // the units the test permuted
  EXPECT_EQ(r.inference.trialsB, 8);
  EXPECT_TRUE(r.inference.exhaustive);
  EXPECT_EQ(r.inference.permutations, 165);  // C(11, 3): walkers of A with trials of B, not C(16, 8) trials
  const nlohmann::json j = report::ReportWriter::summary(r);
  EXPECT_EQ(j["inference"]["units"], "walkers of A, trials of B");
  EXPECT_EQ(j["inference"]["unit_a"], "walker");
  EXPECT_EQ(j["inference"]["units_a"], 3);
  EXPECT_EQ(j["inference"]["trials_a"], 8);
  EXPECT_EQ(j["performers"]["a"]["walkers"][0]["name"], "cmu-02");
  EXPECT_EQ(j["performers"]["a"]["units"], 3);

  // Two walkers are too few units: descriptive, and the reason says walkers.
  cli::PerformerStrides two = side("07+35", a);
  std::vector<analysis::Stride> kept;
  std::vector<std::string> keptWalkers;
  for (std::size_t i = 0; i < two.strides.size(); ++i)
    if (two.walkers[i] != "cmu-02") {
      kept.push_back(two.strides[i]);
      keptWalkers.push_back(two.walkers[i]);
    }
  two.strides = kept;
  two.walkers = keptWalkers;
  two.walkerSources.assign(kept.size(), "cmu file name");
  const report::ComparisonResult d = cli::compareStrides(cmuTraining().model, two, side("07 rest", b));
  EXPECT_FALSE(d.inference.computed);
  EXPECT_NE(d.inference.reason.find("07+35 has 2 walker(s), 07 rest 8 trial(s)"), std::string::npos) << d.inference.reason;
  EXPECT_NE(d.inference.reason.find("at least 3 units per performer"), std::string::npos) << d.inference.reason;

  // Told that one person walked all of A, its 8 trials are the units again.
  cli::PerformerStrides one = side("one", a);
  one.walkers.assign(one.strides.size(), "one person");
  const report::ComparisonResult o = cli::compareStrides(cmuTraining().model, one, side("07 rest", b));
  EXPECT_EQ(o.a.unit, "trial");
  EXPECT_EQ(o.a.units, 8);
  EXPECT_EQ(o.inference.permutations, 2000);  // C(16, 8) = 12870 relabellings: 2000 drawn
  // Unknown walkers (no walkers given, as before): trials are the units.
  const report::ComparisonResult u = cli::compareStrides(cmuTraining().model, performer("unknown", a.strides), side("07 rest", b));
  EXPECT_EQ(u.a.unit, "trial");
  EXPECT_EQ(u.a.units, 8);
}
}  // namespace ASPACE_TEST_FILE
