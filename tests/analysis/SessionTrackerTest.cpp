// SessionTracker in-process on real recordings: a walker left out of training (CMU 35, model of
// CMU 07), the same numbers `aspace evaluate` reports, constant allocation-free work per frame,
// and clear errors for labels that cannot give the posture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stream/OnlineFixture.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/model/ModelFile.h"
#include "aspace/analysis/SessionTracker.h"
#include "common/AllocationCounter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::analysis;
using analysis::PhaseTrackerEvent;
using analysis::TrackingStatus;

namespace {
std::shared_ptr<const OnlineModel> model07() {
  static std::shared_ptr<const OnlineModel> m;
  if (!m && !test::subject07Model().empty()) m = OnlineModel::fromActionModel(model::ModelFile::load(test::subject07Model()));
  return m;
}

std::vector<double> framesOf(const acquisition::FileFrameSource& src, int k) {
  proto::MarkerFrame f;
  src.fill(k, 0, f);
  std::vector<double> xyz(f.xyz().begin(), f.xyz().end());
  return xyz;
}
}  // namespace

TEST(OnlineModel, ReferenceFromTheSubject07Model) {
  const auto m = model07();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->dimension(), 37);
  EXPECT_EQ(m->m(), 7);  // 95 % of the variance of subject 07's postures
  EXPECT_EQ(m->reference.phaseBins(), 100);
  EXPECT_EQ(m->reference.keyframe_phase.size(), 5u);
  EXPECT_EQ(m->reference_postures.rows(), 100);
  EXPECT_EQ(m->limb_names.size(), 12u);
  EXPECT_EQ(m->limb_names.front(), "hip");
  for (const auto& e : m->limb_entries) EXPECT_EQ(e.size(), 3u);
  EXPECT_EQ(m->reference.validate(), "");
}

TEST(SessionTracker, TracksAWalkerLeftOutOfTrainingAndMatchesEvaluate) {
  const auto m = model07();
  ASSERT_TRUE(m);
  const auto rec = acquisition::readRecording(test::kCmu + "35_02.amc");
  const acquisition::FileFrameSource src(rec, 30.0);
  SessionTracker tracker(m, src.resampled().labels, rec.declared_up_axis, 30.0);
  EXPECT_EQ(tracker.markerSetName(), "cmu-asf");
  std::vector<double> completions;
  std::vector<int> keyframes;
  int summaries = 0;
  double acquired = -1;
  for (int k = 0; k < src.framesPerPass(); ++k) {
    const auto xyz = framesOf(src, k);
    tracker.process(xyz.data(), k / 30.0);
    EXPECT_TRUE(tracker.postureValid()) << k;
    for (const auto& e : tracker.events()) {
      if (e.kind == PhaseTrackerEvent::Kind::StrideCompleted) completions.push_back(e.time_s);
      if (e.kind == PhaseTrackerEvent::Kind::KeyFrame) keyframes.push_back(e.keyframe);
      if (e.kind == PhaseTrackerEvent::Kind::TrackingAcquired && acquired < 0) acquired = e.time_s;
    }
    if (tracker.strideSummaryReady()) {
      ++summaries;
      for (int l = 0; l < tracker.limbDeviation().size(); ++l) {
        EXPECT_GT(tracker.limbDeviation()[l], 0.0);
        EXPECT_LT(tracker.limbDeviation()[l], 0.6) << m->limb_names[l] << " deviates by more than 34 degrees";
      }
    }
  }
  ASSERT_TRUE(tracker.upAxis());
  EXPECT_EQ(tracker.upAxis()->axis, 1);
  EXPECT_EQ(tracker.upAxis()->sign, 1);
  // The same run as `aspace evaluate --model <07> 35_02.amc` (golden values, this model).
  EXPECT_NEAR(acquired, 0.23333333, 1e-6);
  ASSERT_EQ(completions.size(), 3u);
  for (std::size_t i = 1; i < keyframes.size(); ++i) EXPECT_EQ(keyframes[i], (keyframes[i - 1] + 1) % 5);
  EXPECT_GE(summaries, 2);
  EXPECT_EQ(tracker.estimate().status, TrackingStatus::Locked);
  EXPECT_GT(tracker.estimate().stride_hz, 0.7);
  EXPECT_LT(tracker.estimate().stride_hz, 1.1);
}

// One pass of `file` through a tracker of the subject 07 model under `calibration`: every frame's
// estimate and the foot events, for comparing calibrations frame by frame.
struct CalibratedRun {
  std::vector<PhaseEstimate> estimates;
  std::vector<FootEvent> strikes;
  std::vector<int> strike_frames;  // frame that reported each strike
  double session_bias = 0;
  int session_bias_peaks = 0;
};
CalibratedRun runCalibrated(const std::string& file, const TrackerCalibration& calibration) {
  const auto m = OnlineModel::fromActionModel(model::ModelFile::load(test::subject07Model()), calibration);
  const auto rec = acquisition::readRecording(file);
  const acquisition::FileFrameSource src(rec, 30.0);
  SessionTracker tracker(m, src.resampled().labels, rec.declared_up_axis, 30.0);
  CalibratedRun run;
  for (int k = 0; k < src.framesPerPass(); ++k) {
    const auto xyz = framesOf(src, k);
    run.estimates.push_back(tracker.process(xyz.data(), k / 30.0));
    for (const FootEvent& f : tracker.footEvents())
      if (f.kind == FootEvent::Kind::Strike) {
        run.strikes.push_back(f);
        run.strike_frames.push_back(k);
      }
  }
  run.session_bias = tracker.sessionBias();
  run.session_bias_peaks = tracker.sessionBiasPeaks();
  return run;
}

TEST(SessionTracker, SessionBiasMovesThePublishedPhaseByTheShrunkHeelResidualOnly) {
  if (test::subject07Model().empty()) GTEST_SKIP() << "no subject 07 model";
  const std::string file = test::kCmu + "35_02.amc";
  const CalibratedRun off = runCalibrated(file, {});
  EXPECT_EQ(off.session_bias, 0.0);  // off by default (docs/accuracy.md, "Session bias")
  EXPECT_EQ(off.session_bias_peaks, 0);
  TrackerCalibration on;
  on.session_bias_gain = 1;
  on.session_bias_prior = 4;
  const CalibratedRun plus = runCalibrated(file, on);
  on.session_bias_gain = -1;
  const CalibratedRun minus = runCalibrated(file, on);
  // Three strides, both feet: a residual from (nearly) every heel peak seen while locked.
  EXPECT_GE(plus.session_bias_peaks, 4);
  EXPECT_EQ(plus.session_bias_peaks, minus.session_bias_peaks);
  EXPECT_GT(std::abs(plus.session_bias), 1e-4);
  EXPECT_LE(std::abs(plus.session_bias), 0.05);
  EXPECT_NEAR(plus.session_bias, -minus.session_bias, 1e-12);
  // The belief never sees the offset: every frame's phase is the default run's plus the offset in
  // use (which only changes at heel peaks), and the frequency is the same.
  ASSERT_EQ(plus.estimates.size(), off.estimates.size());
  int shifted = 0;
  double last_offset = 0;
  for (std::size_t k = 0; k < off.estimates.size(); ++k) {
    double d = plus.estimates[k].phase - off.estimates[k].phase;
    d -= std::floor(d + 0.5);
    EXPECT_NEAR(plus.estimates[k].stride_hz, off.estimates[k].stride_hz, 1e-12) << k;
    EXPECT_LE(std::abs(d), 0.05 + 1e-9) << k;
    if (std::abs(d) > 1e-9) ++shifted;
    last_offset = d;
  }
  EXPECT_GT(shifted, 30);
  EXPECT_NEAR(last_offset, plus.session_bias, 1e-9);
}

TEST(SessionTracker, StrikeDelayScalesWithTheTrackedStride) {
  if (test::subject07Model().empty()) GTEST_SKIP() << "no subject 07 model";
  const std::string file = test::kCmu + "35_02.amc";
  TrackerCalibration at_peak;
  at_peak.strike_delay_s = 0;
  at_peak.strike_delay_cycles = 0;
  const CalibratedRun peaks = runCalibrated(file, at_peak);  // strikes at the heel peaks themselves
  const TrackerCalibration defaults;
  EXPECT_EQ(defaults.strike_delay_cycles, 0.029);
  const CalibratedRun scaled = runCalibrated(file, defaults);
  ASSERT_GE(peaks.strikes.size(), 5u);
  ASSERT_EQ(scaled.strikes.size(), peaks.strikes.size());
  for (std::size_t i = 0; i < peaks.strikes.size(); ++i) {
    // Found (and, with no delay, reported) at frame k, with the stride frequency of frame k - 1.
    const int k = peaks.strike_frames[i];
    ASSERT_GT(k, 0);
    const double hz = peaks.estimates[static_cast<std::size_t>(k - 1)].stride_hz;
    EXPECT_EQ(scaled.strikes[i].right, peaks.strikes[i].right);
    EXPECT_NEAR(scaled.strikes[i].time_s - peaks.strikes[i].time_s, 0.029 / hz, 1e-9) << i;
    // 35_02 walks at 0.8–1 strides/s: 29–36 ms after the peak, more than the constant 27 ms.
    EXPECT_GT(0.029 / hz, 0.027) << i;
    EXPECT_GE(scaled.strike_frames[i], k);
  }
  // The delays do not touch the phase.
  for (std::size_t k = 0; k < peaks.estimates.size(); ++k) EXPECT_EQ(scaled.estimates[k].phase, peaks.estimates[k].phase);
  // A calibration out of range is an error naming the value, not a silently odd delay.
  const auto action = model::ModelFile::load(test::subject07Model());
  TrackerCalibration bad;
  bad.strike_delay_cycles = -0.01;
  EXPECT_THROW(OnlineModel::fromActionModel(action, bad), std::invalid_argument);
  bad.strike_delay_cycles = 0.029;
  bad.session_bias_prior = -1;
  EXPECT_THROW(OnlineModel::fromActionModel(action, bad), std::invalid_argument);
}

TEST(SessionTracker, AllocatesNothingPerFrameAndCoastsWhenFramesAreMissing) {
  const auto m = model07();
  ASSERT_TRUE(m);
  const auto rec = acquisition::readRecording(test::kCmu + "35_03.amc");
  const acquisition::FileFrameSource src(rec, 30.0);
  SessionTracker tracker(m, src.resampled().labels, 'y', 30.0);
  std::vector<std::vector<double>> frames;
  for (int k = 0; k < src.framesPerPass(); ++k) frames.push_back(framesOf(src, k));
  tracker.process(frames[0].data(), 0.0);
  if (!aspace::testing::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  aspace::testing::AllocationCounter counter;
  for (int k = 1; k < static_cast<int>(frames.size()); ++k) {
    // Every 10th frame never arrives; every 7th has no usable posture (all markers missing).
    if (k % 10 == 0) continue;
    if (k % 7 == 0) {
      std::fill(frames[k].begin(), frames[k].end(), NAN);
    }
    tracker.process(frames[k].data(), k / 30.0);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(tracker.estimate().status, TrackingStatus::Locked);
}

TEST(SessionTracker, LabelsThatCannotGiveTheFullBodyAreAClearError) {
  const auto m = model07();
  ASSERT_TRUE(m);
  ASSERT_TRUE(m->lower_body) << "aspace train stores the lower-body twin of a full-body model";
  // Joint centres without arms: the full-body model tracks them with its lower-body twin ...
  const auto rec =
      acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/trc/opensim/dataWithBlanksForMissingMarkers.trc");
  const SessionTracker twin(m, rec.markers.labels, 0, 30.0);
  EXPECT_EQ(twin.model().variant, PostureVariant::LowerBody);
  // ... and a model without the twin says what is missing and which train would serve.
  auto alone = std::make_shared<OnlineModel>(*m);
  alone->lower_body.reset();
  try {
    SessionTracker tracker(alone, rec.markers.labels, 0, 30.0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "marker set 'opensim-joint-centres' on the session's labels cannot give the full-body posture the model "
              "needs; missing joints: left_shoulder, right_shoulder, left_elbow, right_elbow, left_wrist, right_wrist, "
              "head; the model carries no lower-body variant: train one with `aspace train TRIALS --variant lower`");
  }
  try {
    SessionTracker tracker(m, {"a", "b", "c"}, 0, 30.0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no marker-set preset matches the session's 3 labels"), std::string::npos)
        << e.what();
  }
}

TEST(Evaluate, LeaveOneWalkerOutOnCmu35ReportsEveryMetric) {
  std::vector<std::string> argv{ASPACE_BINARY, "evaluate", test::kCmu + "35_02.amc", test::kCmu + "02_01.amc", "--json",
                                "--model", test::subject07Model()};
  test::ChildProcess p("evaluate", argv);
  ASSERT_EQ(p.wait(60000), 0) << p.err();
  const auto out = test::lines(p.out());
  ASSERT_EQ(out.size(), 2u) << p.out();
  for (const auto& line : out) {
    const auto j = nlohmann::json::parse(line);
    for (const char* key : {"phase_rmse_pct", "stride_start_error_ms", "missed_strides", "acquire_s",
                            "keyframe_order_errors", "truth"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["truth"], "kinematic");  // CMU files carry no foot-strike events
    EXPECT_TRUE(j["scored"].get<bool>()) << line;
    EXPECT_EQ(j["by_truth"]["kinematic"]["landmark"]["right"], "ankle");  // the CMU skeleton has no heel
    EXPECT_LT(j["phase_rmse_pct"].get<double>(), 5.0) << line;
    EXPECT_GE(j["acquire_s"].get<double>(), 0.0) << line;
    EXPECT_LT(j["acquire_s"].get<double>(), 1.0) << line;
    EXPECT_EQ(j["keyframe_order_errors"], 0) << line;
  }
  const auto first = nlohmann::json::parse(out[0]);
  EXPECT_NEAR(first["phase_rmse_pct"].get<double>(), 1.4772220858157989, 1e-6);
  // Event times come from a single-precision belief: golden to 1 µs (10 ns seen between builds).
  EXPECT_NEAR(first["stride_start_error_ms"].get<double>(), 20.007903196024746, 1e-3);
  EXPECT_EQ(first["missed_strides"], 0);
  EXPECT_GE(first["heel_observations"].get<int>(), 8);  // both heels' peaks and troughs, 3+ strides in 3.4 s

  // The same walk on the aSpace posture alone (heel peak and trough observations off): worse on
  // both counts.
  argv.insert(argv.begin() + 3, {"--heel-peak-sd", "0", "--heel-trough-sd", "0"});
  test::ChildProcess posture_only("evaluate", argv);
  ASSERT_EQ(posture_only.wait(60000), 0) << posture_only.err();
  const auto alone = nlohmann::json::parse(test::lines(posture_only.out()).at(0));
  EXPECT_NEAR(alone["phase_rmse_pct"].get<double>(), 2.3687106069649846, 1e-6);
  EXPECT_EQ(alone["heel_observations"], 0);
  EXPECT_NEAR(alone["stride_start_error_ms"].get<double>(), 44.7673678412811, 1e-3);

  test::ChildProcess bad("evaluate", {ASPACE_BINARY, "evaluate", test::kCmu + "35_02.amc", "--model", "/no/such.model"});
  EXPECT_EQ(bad.wait(10000), 1);
  EXPECT_NE(bad.err().find("/no/such.model"), std::string::npos) << bad.err();
}

TEST(Evaluate, TraceWritesEveryFrameAndAnUnwritableTraceIsAClearError) {
  const std::string trace = std::string(::testing::TempDir()) + "aspace_trace_" + std::to_string(::getpid()) + ".csv";
  test::ChildProcess p("evaluate", {ASPACE_BINARY, "evaluate", test::kCmu + "35_02.amc", "--json", "--model",
                                    test::subject07Model(), "--trace", trace});
  ASSERT_EQ(p.wait(60000), 0) << p.err();
  const auto j = nlohmann::json::parse(test::lines(p.out()).at(0));
  std::ifstream in(trace);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "trial,time_s,phase,truth_phase,confidence,status,stride_hz,distance,scored");
  int rows = 0, scored = 0;
  while (std::getline(in, row)) {
    ++rows;
    scored += row.ends_with(",1");
    if (row.ends_with(",1")) {  // a scored row has a truth phase
      const auto after_phase = row.find(',', row.find(',', row.find(',') + 1) + 1);
      EXPECT_NE(row.compare(after_phase + 1, 3, "nan"), 0) << row;
    }
  }
  EXPECT_EQ(rows, j["frames"].get<int>());
  EXPECT_EQ(scored, j["frames_scored"].get<int>());  // truth phase exactly where the score counts frames
  std::remove(trace.c_str());

  test::ChildProcess bad("evaluate", {ASPACE_BINARY, "evaluate", test::kCmu + "35_02.amc", "--model",
                                      test::subject07Model(), "--trace", "/no/such/dir/trace.csv"});
  EXPECT_EQ(bad.wait(60000), 1);
  EXPECT_NE(bad.err().find("/no/such/dir/trace.csv: cannot open for writing"), std::string::npos) << bad.err();
}

TEST(SessionTracker, DeclaredUpAxisServesUntilTheDataDecideAndAContradictionIsReported) {
  const auto m = model07();
  ASSERT_TRUE(m);
  // CMU 35_02 stands along +y (the ASF says so too). Declared z, as a mislabelled file would:
  // the first frames lack the legs, so nothing contradicts the declaration yet and it is used;
  // once the feet are seen the data decide, and the contradiction is reported.
  const auto rec = acquisition::readRecording(test::kCmu + "35_02.amc");
  const acquisition::FileFrameSource src(rec, 30.0);
  const auto& labels = src.resampled().labels;
  std::vector<int> legs;
  for (int i = 0; i < static_cast<int>(labels.size()); ++i)
    for (const char* l : {"ltibia", "rtibia", "lfoot", "rfoot", "ltoes", "rtoes"})
      if (labels[i] == l) legs.push_back(i);
  ASSERT_EQ(legs.size(), 6u);
  SessionTracker declared_z(m, labels, 'z', 30.0);
  SessionTracker declared_y(m, labels, 'y', 30.0);
  EXPECT_EQ(declared_z.upAxisSource(), SessionTracker::UpAxisSource::None);
  int strides_z = 0, strides_y = 0;
  for (int k = 0; k < src.framesPerPass(); ++k) {
    auto xyz = framesOf(src, k);
    if (k < 5)
      for (int i : legs) xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = NAN;
    declared_z.process(xyz.data(), k / 30.0);
    declared_y.process(xyz.data(), k / 30.0);
    if (k == 0) {
      EXPECT_EQ(declared_z.upAxisSource(), SessionTracker::UpAxisSource::Declared);
      ASSERT_TRUE(declared_z.upAxis());
      EXPECT_EQ(declared_z.upAxis()->axis, 2);
      EXPECT_FALSE(declared_z.upAxisConflict());
    }
    for (const auto& e : declared_z.events()) strides_z += e.kind == PhaseTrackerEvent::Kind::StrideCompleted;
    for (const auto& e : declared_y.events()) strides_y += e.kind == PhaseTrackerEvent::Kind::StrideCompleted;
  }
  EXPECT_EQ(declared_z.upAxisSource(), SessionTracker::UpAxisSource::Detected);
  EXPECT_EQ(declared_z.upAxis()->axis, 1);
  EXPECT_EQ(declared_z.upAxis()->sign, 1);
  EXPECT_TRUE(declared_z.upAxisConflict());
  EXPECT_FALSE(declared_y.upAxisConflict());
  // After the first frames the wrong declaration leaves no trace: the same strides are tracked.
  EXPECT_EQ(strides_z, 3);
  EXPECT_EQ(strides_z, strides_y);
}

TEST(UpAxisRule, DominantComponentAboveTenCentimetres) {
  using analysis::UpAxisRule;
  EXPECT_FALSE(UpAxisRule::fromVector(Eigen::Vector3d(0.02, 0.09, -0.05)));  // not a standing body
  const auto down = UpAxisRule::fromVector(Eigen::Vector3d(0.3, -1.4, 0.2));
  ASSERT_TRUE(down);
  EXPECT_EQ(down->axis, 1);
  EXPECT_EQ(down->sign, -1);
  EXPECT_EQ(UpAxisRule::fromVector(Eigen::Vector3d(0.1, 0.2, 0.9))->axis, 2);
  EXPECT_EQ(analysis::UpAxis::declared('Z')->axis, 2);
  EXPECT_FALSE(analysis::UpAxis::declared(0));
  EXPECT_FALSE(analysis::UpAxis::declared('w'));
}
}  // namespace ASPACE_TEST_FILE
