#include "aspace/analysis/CurveBand.h"

#include "aspace/analysis/CurveStatistics.h"

namespace aspace::analysis {

CurveBand& CurveBand::compute(const std::vector<Eigen::MatrixXd>& curves) {
  count_ = static_cast<int>(curves.size());
  mean_.resize(0, 0);
  sd_.resize(0, 0);
  if (curves.size() < 2) {
    status_ = Status::TooFewCurves;
    return *this;
  }
  const Eigen::Index U = curves[0].rows(), d = curves[0].cols();
  for (const auto& c : curves) {
    if (c.rows() != U || c.cols() != d || U == 0) {
      status_ = Status::ShapeMismatch;
      return *this;
    }
    if (!c.allFinite()) {
      status_ = Status::NonFinite;
      return *this;
    }
  }
  curveMeanSd(curves, mean_, sd_);
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
