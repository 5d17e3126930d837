#pragma once
// Real strides for the aSpace tests: CMU ASF/AMC walks (data/amc/cmu, 120 Hz) -> 30 Hz marker
// frames -> full-body posture vectors (body branch: PostureExtractor) -> right-foot strides
// detected from coordinates (FootStrikeDetector, StrideSegmenter). Both foot strikes included.
#include <string>
#include <vector>

#include "aspace/acquisition/AmcReader.h"
#include "aspace/analysis/FootStrikeDetector.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/Resampler.h"
#include "aspace/analysis/Stride.h"
#include "aspace/analysis/StrideSegmenter.h"
#include "aspace/analysis/UpAxisDetector.h"

namespace aspace::testing {

inline std::vector<analysis::Stride> cmuStrides(const std::string& amc) {
  using namespace aspace::analysis;
  const acquisition::Recording r = acquisition::AmcReader::read(std::string(ASPACE_DATA_DIR) + "/amc/cmu/" + amc);
  const MarkerSequence m = Resampler(30.0).resample(r.markers);
  const MarkerSetChoice choice = MarkerSetCatalog::choose(m.labels);
  UpAxisDetector up;
  up.compute(m, choice.binding);
  PostureExtractor::Options options;
  options.variant = PostureVariant::FullBody;
  options.to_internal = up.upAxis().toInternal();
  const PostureSequence p = PostureExtractor(choice.binding, options, 30.0).extractAll(m);
  const auto strikes = FootStrikeDetector().detect(p, true, 0.0);
  std::vector<Stride> out;
  for (const StrideSpan& span : StrideSegmenter().segment(strikes, 0.0, p.frameCount(), "detected")) {
    Stride s;
    const int F = span.last_frame - span.first_frame + 1;
    s.postures = p.values.middleRows(span.first_frame, F);
    s.valid.resize(F);
    for (int f = 0; f < F; ++f) s.valid(f) = p.valid[span.first_frame + f] != 0;
    s.source = amc;
    out.push_back(std::move(s));
  }
  return out;
}

inline std::vector<std::string> fullBodyNames() {
  std::vector<std::string> names;
  for (int i = 0; i < analysis::BodyModel::postureSize(analysis::PostureVariant::FullBody); ++i)
    names.push_back(analysis::BodyModel::entryName(analysis::PostureVariant::FullBody, i));
  return names;
}

}  // namespace aspace::testing
