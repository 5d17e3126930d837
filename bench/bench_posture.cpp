// Cost of one marker frame -> posture vector on the online path (PostureExtractor::extract),
// beside baselines on the same real frames: copying the frame's marker coordinates, and computing
// the joints only. Data: c3d/btk/PiG_Motion-FlatFoot-Full.c3d (193 labels, Plug-in Gait) resampled
// to 30 Hz, and amc/cmu/07_06.amc (CMU ASF, 30 bone ends).
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/Resampler.h"
#include "aspace/analysis/UpAxisDetector.h"

using namespace aspace;
using namespace aspace::analysis;

namespace {
struct Fixture {
  MarkerSequence frames;  // 30 Hz, valid full-body frames only
  MarkerSetChoice choice;
  PostureExtractor::Options options;
};

const Fixture& fixture(const char* rel) {
  static std::map<std::string, Fixture> cache;
  auto it = cache.find(rel);
  if (it != cache.end()) return it->second;
  Fixture f;
  const auto r = acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/" + rel);
  MarkerSequence all = Resampler(30.0).resample(r.markers);
  f.choice = MarkerSetCatalog::choose(all);
  UpAxisDetector up;
  up.compute(all, f.choice.binding);
  f.options.to_internal = up.upAxis().toInternal();
  // Keep frames where all 15 joints exist, so every call does the full computation.
  std::vector<int> keep;
  JointFrame j;
  for (int k = 0; k < all.frameCount(); ++k) {
    f.choice.binding.computeJoints(all.positions.row(k).data(), j);
    if ((j.valid & BodyModel::requiredJoints(PostureVariant::FullBody)) == BodyModel::requiredJoints(PostureVariant::FullBody))
      keep.push_back(k);
  }
  f.frames.labels = all.labels;
  f.frames.rate_hz = 30.0;
  f.frames.positions.resize(static_cast<Eigen::Index>(keep.size()), all.positions.cols());
  for (size_t k = 0; k < keep.size(); ++k) f.frames.positions.row(static_cast<Eigen::Index>(k)) = all.positions.row(keep[k]);
  return cache.emplace(rel, std::move(f)).first->second;
}

void BM_CopyFrame(benchmark::State& state, const char* rel) {
  const Fixture& f = fixture(rel);
  std::vector<double> dst(static_cast<size_t>(f.frames.positions.cols()));
  Eigen::Index k = 0;
  for (auto _ : state) {
    std::memcpy(dst.data(), f.frames.positions.row(k).data(), dst.size() * sizeof(double));
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
    if (++k == f.frames.positions.rows()) k = 0;
  }
  state.counters["markers"] = static_cast<double>(f.frames.labels.size());
}

void BM_JointsOnly(benchmark::State& state, const char* rel) {
  const Fixture& f = fixture(rel);
  JointFrame j;
  Eigen::Index k = 0;
  for (auto _ : state) {
    f.choice.binding.computeJoints(f.frames.positions.row(k).data(), j);
    benchmark::DoNotOptimize(j);
    if (++k == f.frames.positions.rows()) k = 0;
  }
}

void BM_FrameToPosture(benchmark::State& state, const char* rel) {
  const Fixture& f = fixture(rel);
  PostureExtractor e(f.choice.binding, f.options, 30.0);
  double x[37];
  Eigen::Index k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e.extract(f.frames.positions.row(k).data(), x));
    benchmark::DoNotOptimize(x);
    if (++k == f.frames.positions.rows()) k = 0;
  }
}
}  // namespace

BENCHMARK_CAPTURE(BM_CopyFrame, pig, "c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
BENCHMARK_CAPTURE(BM_JointsOnly, pig, "c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
BENCHMARK_CAPTURE(BM_FrameToPosture, pig, "c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
BENCHMARK_CAPTURE(BM_CopyFrame, cmu, "amc/cmu/07_06.amc");
BENCHMARK_CAPTURE(BM_JointsOnly, cmu, "amc/cmu/07_06.amc");
BENCHMARK_CAPTURE(BM_FrameToPosture, cmu, "amc/cmu/07_06.amc");

BENCHMARK_MAIN();
