#include "aspace/analysis/LinearTimeNormaliser.h"

#include "aspace/analysis/StrideManifold.h"

namespace aspace::analysis {

LinearTimeNormaliser& LinearTimeNormaliser::compute(const Eigen::MatrixXd& values, const ValidFlags& valid) {
  samples_.resize(0, 0);
  StrideManifold g;
  g.compute(values, valid);
  switch (g.info()) {
    case StrideManifold::Status::Ok: break;
    case StrideManifold::Status::EndpointInvalid: status_ = Status::EndpointInvalid; return *this;
    case StrideManifold::Status::NonFinite: status_ = Status::NonFinite; return *this;
    default: status_ = Status::TooFewValidFrames; return *this;
  }
  samples_.resize(kSamples, values.cols());
  Eigen::VectorXd y(values.cols());
  for (int i = 0; i < kSamples; ++i) {
    g.spline().evaluate(phase(i), y);
    samples_.row(i) = y.transpose();
  }
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
