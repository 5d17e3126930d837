// `aspace train` on real recordings: the training job on CMU subjects 7 and 35 (golden figures,
// the aSpace's algebra on real postures, arc-length uniformity of the p-action), the command's
// JSON, `aspace model show`, lossless save/load, and the errors for unusable inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "CliFixtures.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/PAction.h"
#include "aspace/analysis/StrideManifold.h"
#include "aspace/model/ModelFile.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::testing;

// Golden figures of the real data (docs/comparison.md). Key-frame % of cycle: circular means over
// the 43 training strides of their synchronised positions.
#define GOLDEN_STRIDES 43
#define GOLDEN_POSTURES 1528
#define GOLDEN_M 7
#define GOLDEN_EXPLAINED 0.951259243259386
#define GOLDEN_PCT {1.4655887144692512, 14.884985751675897, 28.533508185140672, 45.570125621584786, 66.13519397942729, 82.55184517813399}
#define GOLDEN_ARC {0.0, 0.1581944076896421, 0.33289040258719327, 0.48410474025299793, 0.6637463777880197, 0.8573265502195593}
#define GOLDEN_RIGHT_HEEL_PEAK 0.95204087342852961
#define GOLDEN_LEFT_HEEL_PEAK 0.45967875920072149
#define GOLDEN35_STRIDES 30
#define GOLDEN35_M 4
#define GOLDEN_BOOTSTRAP_M (std::vector<int>{7, 8, 7, 7, 7, 7, 7, 7})
#define GOLDEN_BOOTSTRAP_K (std::vector<int>{6, 7, 6, 6, 5, 6, 6, 5})
#define GOLDEN_BOOTSTRAP_PRESENCE_82 0.75
#define GOLDEN_RULED_PCT {1.4655887144692512, 14.884985751675897, 28.533508185140672, 45.570125621584786, 66.135193979427285}
#define GOLDEN_RULED_ARC {0.0, 0.16323449499607554, 0.3399880954614119, 0.49379196885825877, 0.66749777583096626}

TEST(TrainJob, CmuSubjects7And35GoldenFigures) {
  const cli::TrainingResult& r = cmuTraining();
  const analysis::ActionModel& m = r.model;
  ASSERT_EQ(r.trials.size(), 25u);
  for (const auto& t : r.trials) {
    EXPECT_TRUE(t.usable) << t.file << ": " << t.error;
    EXPECT_EQ(t.markerSet, "cmu-asf") << t.file;
    EXPECT_EQ(t.variant, "full") << t.file;
    EXPECT_EQ(t.strideSource, "detected") << t.file;  // AMC files carry no foot-strike events
  }
  EXPECT_TRUE(r.skipped.empty());
  EXPECT_EQ(m.variant, "full-body-37");
  EXPECT_EQ(m.markerSets, std::vector<std::string>{"cmu-asf"});
  EXPECT_EQ(m.dimension(), 37);
  EXPECT_EQ(m.stridesUsed, GOLDEN_STRIDES);
  EXPECT_EQ(m.postureCount, GOLDEN_POSTURES);
  EXPECT_EQ(m.m, GOLDEN_M);
  EXPECT_NEAR(m.aspace().explainedVariance(), GOLDEN_EXPLAINED, 1e-9);
  const std::vector<double> pct = GOLDEN_PCT, arc = GOLDEN_ARC;
  ASSERT_EQ(m.keyFrameCount(), static_cast<int>(pct.size()));
  for (int k = 0; k < m.keyFrameCount(); ++k) {
    EXPECT_NEAR(m.keyFrames[k].gaitCyclePercent, pct[k], 1e-6) << k;
    EXPECT_NEAR(m.keyFrames[k].arc, arc[k], 1e-8) << k;
  }
  // Heel peaks (the online tracker's heel observations): right just before the right strike, left
  // near mid-cycle, measured on every stride.
  EXPECT_EQ(m.rightHeelPeak.strides, GOLDEN_STRIDES);
  EXPECT_EQ(m.leftHeelPeak.strides, GOLDEN_STRIDES);
  EXPECT_NEAR(m.rightHeelPeak.phase, GOLDEN_RIGHT_HEEL_PEAK, 1e-9);
  EXPECT_NEAR(m.leftHeelPeak.phase, GOLDEN_LEFT_HEEL_PEAK, 1e-9);
  // Heel troughs (model file 1.3): each heel farthest behind the pelvis just before its foot off
  // (right ~60 %, left ~10 % of the cycle), on every stride.
  EXPECT_EQ(m.rightHeelTrough.strides, GOLDEN_STRIDES);
  EXPECT_EQ(m.leftHeelTrough.strides, GOLDEN_STRIDES);
  EXPECT_NEAR(m.rightHeelTrough.phase, 0.5670771530550571, 1e-9);
  EXPECT_NEAR(m.leftHeelTrough.phase, 0.07113213640261691, 1e-9);
  EXPECT_LT(m.rightHeelTrough.sd, 0.01);
}

TEST(TrainJob, ASpaceAlgebraOnRealPostures) {
  const analysis::ActionModel& m = cmuTraining().model;
  const Eigen::MatrixXd& E = m.eigenvectors;
  EXPECT_LT((E.transpose() * E - Eigen::MatrixXd::Identity(37, 37)).cwiseAbs().maxCoeff(), 1e-10);
  for (int k = 1; k < 37; ++k) EXPECT_GE(m.eigenvalues(k - 1), m.eigenvalues(k)) << k;
  // Reconstruction error with m components equals the discarded variance: the mean squared
  // residual of the pooled training postures (divided by N − 1, as the covariance) = Σ_{k>m} λ_k.
  const cli::TrialStrides pooled = cli::collectStrides(subjects7and35(), cli::TrialOptions{});
  const analysis::ASpace a = m.aspace();
  double residual = 0.0;
  long long count = 0;
  for (const auto& s : pooled.strides)
    for (int f = 0; f < s.frameCount(); ++f) {
      if (!s.isValid(f)) continue;
      const Eigen::VectorXd x = s.postures.row(f).transpose();
      residual += (x - a.backProject(a.project(x))).squaredNorm();
      ++count;
    }
  ASSERT_EQ(count, m.postureCount);
  const double discarded = m.eigenvalues.tail(37 - m.m).sum();
  EXPECT_NEAR(residual / (count - 1), discarded, 1e-9 * m.eigenvalues.sum());
  EXPECT_GT(discarded, 0.0);
}

TEST(TrainJob, PActionArcLengthParameterisationIsUniform) {
  // Equal steps of the arc parameter are equal distances in the aSpace: 400 chords of the real
  // model's p-action each within 1 % of their mean (chords of 1/400 of the loop match the arc to
  // far better than 1 %).
  const analysis::PAction f = cmuTraining().model.pAction();
  ASSERT_EQ(f.info(), analysis::PAction::Status::Ok);
  const int N = 400;
  const int m = cmuTraining().model.m;
  Eigen::VectorXd prev(m), cur(m), first(m);
  f.evaluateAtArc(0.0, first);
  prev = first;
  std::vector<double> chord;
  for (int i = 1; i <= N; ++i) {
    if (i < N) f.evaluateAtArc(double(i) / N, cur);
    else cur = first;
    chord.push_back((cur - prev).norm());
    prev = cur;
  }
  double mean = 0.0;
  for (double c : chord) mean += c / N;
  double worst = 0.0;
  for (double c : chord) worst = std::max(worst, std::abs(c / mean - 1.0));
  std::cout << "p-action chord uniformity: worst relative deviation " << worst << "\n";
  EXPECT_LT(worst, 0.01);
}

TEST(TrainCommand, JsonSummaryModelShowAndLosslessFile) {
  const std::string model = (std::filesystem::temp_directory_path() / "aspace_train_35.aspm").string();
  const RunResult train = runAspace("train " + join(subject35()) + " --out " + model + " --json", "train35");
  ASSERT_EQ(train.status, 0) << train.err;
  const auto j = nlohmann::json::parse(train.out);
  for (const char* field : {"strides_used", "postures", "m", "explained_variance", "keyframes", "skipped", "trials"})
    EXPECT_TRUE(j.contains(field)) << field;
  EXPECT_EQ(j["strides_used"], GOLDEN35_STRIDES);
  EXPECT_EQ(j["m"], GOLDEN35_M);
  EXPECT_EQ(j["trials"].size(), 14u);
  EXPECT_TRUE(j["skipped"].empty());
  ASSERT_GE(j["keyframes"].size(), 3u);
  for (const auto& k : j["keyframes"]) {
    EXPECT_GE(k["phase_pct"].get<double>(), 0.0);
    EXPECT_LT(k["phase_pct"].get<double>(), 100.0);
    EXPECT_GE(k["arc"].get<double>(), 0.0);
    EXPECT_LT(k["arc"].get<double>(), 1.0);
  }
  EXPECT_EQ(j["keyframes"][0]["arc"], 0.0);

  const RunResult show = runAspace("model show " + model + " --json", "show35");
  ASSERT_EQ(show.status, 0) << show.err;
  auto s = nlohmann::json::parse(show.out);
  for (const char* field : {"strides_used", "postures", "m", "explained_variance", "keyframes", "skipped", "eigenvalues", "files"})
    EXPECT_EQ(s[field], j[field]) << field;
  const RunResult text = runAspace("model show " + model, "show35txt");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("key-frames (" + std::to_string(j["keyframes"].size()) + ")"), std::string::npos) << text.out;

  // Lossless: the file's bytes are what encoding the loaded model gives back.
  const analysis::ActionModel loaded = model::ModelFile::load(model);
  const std::string bytes = slurp(model);
  EXPECT_EQ(model::ModelFile::encode(loaded), bytes);
  EXPECT_EQ(loaded.files.size(), 14u);
  EXPECT_EQ(loaded.markerSets, std::vector<std::string>{"cmu-asf"});
  EXPECT_EQ(s["marker_sets"], nlohmann::json::array({"cmu-asf"}));
}

TEST(TrainCommand, ClearErrorsForUnusableInputs) {
  const std::string out = (std::filesystem::temp_directory_path() / "aspace_train_err.aspm").string();
  const std::string data = ASPACE_DATA_DIR;
  // No usable stride: an empty C3D file (no frames) is named with its problem.
  RunResult r = runAspace("train " + data + "/c3d/btk/Empty.c3d --out " + out, "err_empty");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no usable stride in 1 file(s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Empty.c3d"), std::string::npos) << r.err;
  // Fewer than 2 strides: CMU 02_02 holds one right-foot cycle.
  r = runAspace("train " + cmu("02_02.amc") + " --out " + out, "err_one");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("1 usable stride, expected at least 2"), std::string::npos) << r.err;
  // A variant the trials cannot fill: full body from a lower-limb marker set.
  const std::string lower = data + "/c3d/c3d.org/sample00_Vicon/pyCGM2_lower_limb_CGM24_Walking01.c3d";
  r = runAspace("train " + lower + " --variant full --out " + out, "err_variant");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("variant full not fillable"), std::string::npos) << r.err;
  // A missing file among good ones is skipped and reported, not fatal.
  r = runAspace("train " + cmu("35_01.amc") + " " + cmu("35_02.amc") + " " + data + "/nope.c3d --out " + out + " --json",
                "err_missing");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_EQ(j["skipped"][0]["file"], data + "/nope.c3d");
  EXPECT_NE(j["skipped"][0]["reason"].get<std::string>().find("unreadable"), std::string::npos);
  // Bad option values are refused by the parser.
  r = runAspace("train " + cmu("35_01.amc") + " --variant upper --out " + out, "err_opt");
  EXPECT_NE(r.status, 0);
  r = runAspace("model show " + data + "/amc/cmu/35.asf", "err_show");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("35.asf"), std::string::npos) << r.err;
}

namespace {
double cyclicGap(double a, double b) {
  double g = std::abs(a - b);
  g -= std::floor(g);
  return std::min(g, 1.0 - g);
}
}  // namespace

TEST(TrainJob, KeyFramesInvariantToFileOrderAndPlaybackSpeed) {
  const analysis::ActionModel& ref = cmuTraining().model;
  // Files given in reverse order: the same model (sums in another order: 1e-9).
  auto files = subjects7and35();
  std::reverse(files.begin(), files.end());
  const analysis::ActionModel reversed = cli::trainFromFiles(files, {}).model;
  ASSERT_EQ(reversed.keyFrameCount(), ref.keyFrameCount());
  for (int k = 0; k < ref.keyFrameCount(); ++k) {
    EXPECT_NEAR(reversed.keyFrames[k].arc, ref.keyFrames[k].arc, 1e-9) << k;
    EXPECT_NEAR(reversed.keyFrames[k].gaitCyclePercent, ref.keyFrames[k].gaitCyclePercent, 1e-7) << k;
  }
  // Every training stride replayed 20 % slower and faster (resampled by its own manifold).
  const cli::TrialStrides pooled = cli::collectStrides(subjects7and35(), {});
  for (double speed : {0.8, 1.2}) {
    std::vector<analysis::Stride> changed;
    for (const auto& s : pooled.strides) {
      analysis::StrideManifold g;
      ASSERT_EQ(g.compute(s.postures, s.valid).info(), analysis::StrideManifold::Status::Ok);
      const int F = static_cast<int>(std::lround((s.frameCount() - 1) / speed)) + 1;
      analysis::Stride out;
      out.source = s.source;
      out.postures.resize(F, s.postures.cols());
      for (int f = 0; f < F; ++f) out.postures.row(f) = g.spline()(f / double(F - 1)).transpose();
      changed.push_back(std::move(out));
    }
    analysis::ActionModelTrainer::Options o;
    o.dimensionNames = ref.dimensionNames;
    analysis::ActionModelTrainer trainer(o);
    ASSERT_EQ(trainer.compute(changed).info(), analysis::ActionModelTrainer::Status::Ok) << trainer.message();
    const analysis::ActionModel& m = trainer.model();
    ASSERT_EQ(m.keyFrameCount(), ref.keyFrameCount()) << speed;
    double worstP = 0.0, worstArc = 0.0, worstPct = 0.0;
    for (int k = 0; k < m.keyFrameCount(); ++k) {
      worstP = std::max(worstP, cyclicGap(m.keyFrames[k].p, ref.keyFrames[k].p));
      worstArc = std::max(worstArc, std::abs(m.keyFrames[k].arc - ref.keyFrames[k].arc));
      worstPct = std::max(worstPct, 100 * cyclicGap(m.keyFrames[k].gaitCyclePercent / 100, ref.keyFrames[k].gaitCyclePercent / 100));
    }
    std::cout << "speed " << speed << ": worst key-frame shift p " << worstP << ", arc " << worstArc << ", % of cycle "
              << worstPct << "\n";
    // Tolerances: 0.01 of the cycle in p (a third of a 30 Hz frame), 0.02 in arc, 1.5 % of the cycle in
    // the key-frames' mean gait-cycle position (replayed at 1.2x a stride keeps ~28 frames).
    EXPECT_LT(worstP, 0.01) << speed;
    EXPECT_LT(worstArc, 0.02) << speed;
    EXPECT_LT(worstPct, 1.5) << speed;
  }
}

// `train --bootstrap`: resampling the 25 training trials of CMU 7 + 35 (fixed seed) moves m and the
// number of key-frames (issue 18: "6 key-frames" and "m = 7" are not facts of the data), while the
// key-frames that survive stay within a few % of the cycle. Golden values of 8 resamples.
TEST(TrainJob, BootstrapStabilityOfTheCmuModel) {
  const analysis::ActionModel& model = cmuTraining().model;
  analysis::ActionModelTrainer::Options o;
  o.varianceThreshold = model.varianceThreshold;
  o.variant = model.variant;
  o.dimensionNames = model.dimensionNames;
  const auto strides = cli::collectStrides(subjects7and35(), {}).strides;
  const analysis::ActionModel::Stability st = cli::modelStability(model, strides, o, 8, 18);
  ASSERT_EQ(st.resamples, 8);
  ASSERT_EQ(st.m.size(), 8u);
  ASSERT_EQ(st.keyFrames.size(), static_cast<std::size_t>(model.keyFrameCount()));
  std::cout << "m:";
  for (int v : st.m) std::cout << " " << v;
  std::cout << "; k:";
  for (int v : st.keyFrameCounts) std::cout << " " << v;
  std::cout << "\n";
  for (std::size_t k = 0; k < st.keyFrames.size(); ++k) {
    std::cout << "key-frame " << k << " at " << model.keyFrames[k].gaitCyclePercent << ": presence " << st.keyFrames[k].presence
              << " interval " << st.keyFrames[k].lowPercent << " .. " << st.keyFrames[k].highPercent << "\n";
    EXPECT_LE(st.keyFrames[k].lowPercent, st.keyFrames[k].highPercent);
    if (st.keyFrames[k].presence > 0) {
      EXPECT_LT(std::abs(st.keyFrames[k].lowPercent - model.keyFrames[k].gaitCyclePercent), 7.0) << k;
      EXPECT_LT(std::abs(st.keyFrames[k].highPercent - model.keyFrames[k].gaitCyclePercent), 7.0) << k;
    }
  }
  EXPECT_EQ(st.m, GOLDEN_BOOTSTRAP_M);
  EXPECT_EQ(st.keyFrameCounts, GOLDEN_BOOTSTRAP_K);
  EXPECT_DOUBLE_EQ(st.keyFrames[5].presence, GOLDEN_BOOTSTRAP_PRESENCE_82);
  EXPECT_DOUBLE_EQ(st.keyFrames[1].presence, 1.0);

  // The presence rule (issue 18), default share 0.8: over these 8 resamples the 82.6 % key-frame is
  // present in 6 (0.75), so it leaves the model; the other five keep their phases and are renumbered.
  const analysis::ActionModel ruled = cli::applyKeyFramePresenceRule(model, st, strides, o, 0.8);
  ASSERT_EQ(ruled.keyFrameCount(), 5);
  EXPECT_EQ(ruled.m, model.m);
  EXPECT_EQ(ruled.stability.minPresence, 0.8);
  ASSERT_EQ(ruled.stability.dropped.size(), 1u);
  EXPECT_EQ(ruled.stability.dropped[0].detectedIndex, 5);
  EXPECT_EQ(ruled.stability.dropped[0].gaitCyclePercent, model.keyFrames[5].gaitCyclePercent);
  EXPECT_EQ(ruled.stability.dropped[0].p, model.keyFrames[5].p);
  EXPECT_DOUBLE_EQ(ruled.stability.dropped[0].stability.presence, GOLDEN_BOOTSTRAP_PRESENCE_82);
  EXPECT_EQ(ruled.stability.detectedIndex(), (std::vector<int>{0, 1, 2, 3, 4}));
  ASSERT_EQ(ruled.stability.keyFrames.size(), 5u);
  const std::vector<double> pct = GOLDEN_RULED_PCT, arc = GOLDEN_RULED_ARC;
  for (int k = 0; k < 5; ++k) {
    std::cout << "ruled key-frame " << k << " at " << std::setprecision(17) << ruled.keyFrames[k].gaitCyclePercent << " arc "
              << ruled.keyFrames[k].arc << "\n";
    EXPECT_EQ(ruled.keyFrames[k].p, model.keyFrames[k].p) << k;
    EXPECT_EQ(ruled.stability.keyFrames[k].presence, st.keyFrames[k].presence) << k;
    EXPECT_NEAR(ruled.keyFrames[k].gaitCyclePercent, pct[k], 1e-9) << k;
    EXPECT_NEAR(ruled.keyFrames[k].arc, arc[k], 1e-9) << k;
    // Synchronising to five key-frames instead of six leaves the others where they were (to rounding);
    // their arc lengths change, since the p-action no longer passes through 82.6 %.
    EXPECT_NEAR(ruled.keyFrames[k].gaitCyclePercent, model.keyFrames[k].gaitCyclePercent, 1e-9) << k;
  }
  // The file keeps the rule and the dropped key-frame, and its stability lines up with the kept ones.
  const analysis::ActionModel back = model::ModelFile::decode(model::ModelFile::encode(ruled), "ruled.aspm");
  ASSERT_EQ(back.stability.dropped.size(), 1u);
  EXPECT_EQ(back.stability.dropped[0].detectedIndex, 5);
  EXPECT_EQ(back.keyFrameCount(), 5);
  // A share the 82.6 % key-frame reaches keeps the model as trained, with the rule recorded.
  const analysis::ActionModel kept = cli::applyKeyFramePresenceRule(model, st, strides, o, 0.75);
  EXPECT_EQ(kept.keyFrameCount(), 6);
  EXPECT_TRUE(kept.stability.dropped.empty());
  EXPECT_EQ(kept.stability.minPresence, 0.75);
  EXPECT_EQ(kept.keyFrames[5].arc, model.keyFrames[5].arc);
  EXPECT_THROW(cli::applyKeyFramePresenceRule(model, st, strides, o, 1.5), cli::JobError);
}
}  // namespace ASPACE_TEST_FILE
