#include "aspace/analysis/StrideComparison.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "aspace/analysis/CurveBand.h"
#include "aspace/analysis/WelchTest.h"

namespace aspace::analysis {

StrideComparison& StrideComparison::compute(const std::vector<Eigen::MatrixXd>& curvesA,
                                            const std::vector<Eigen::MatrixXd>& curvesB,
                                            const std::vector<std::string>& names) {
  dimensions_.clear();
  ranking_.clear();
  if (curvesA.size() < 2 || curvesB.size() < 2) {
    status_ = Status::TooFewStrides;
    return *this;
  }
  CurveBand bandA, bandB;
  bandA.compute(curvesA);
  bandB.compute(curvesB);
  for (const CurveBand* b : {&bandA, &bandB}) {
    if (b->info() == CurveBand::Status::NonFinite) { status_ = Status::NonFinite; return *this; }
    if (b->info() != CurveBand::Status::Ok) { status_ = Status::ShapeMismatch; return *this; }
  }
  const Eigen::Index U = bandA.mean().rows(), n = bandA.mean().cols();
  if (bandB.mean().rows() != U || bandB.mean().cols() != n) {
    status_ = Status::ShapeMismatch;
    return *this;
  }
  if (static_cast<Eigen::Index>(names.size()) != n ||
      (!options_.angular.empty() && static_cast<Eigen::Index>(options_.angular.size()) != n) ||
      (!options_.limbs.empty() && static_cast<Eigen::Index>(options_.limbs.size()) != n)) {
    status_ = Status::NamesMismatch;
    return *this;
  }
  const int nA = static_cast<int>(curvesA.size()), nB = static_cast<int>(curvesB.size());
  dimensions_.resize(n);
  for (Eigen::Index d = 0; d < n; ++d) {
    Dimension& out = dimensions_[d];
    out.name = names[d];
    out.limb = options_.limbs.empty() ? names[d] : options_.limbs[d];
    out.angular = options_.angular.empty() || options_.angular[d];
    const double scale = out.angular ? 180.0 / M_PI : 1.0;
    out.meanA = bandA.mean().col(d) * scale;
    out.meanB = bandB.mean().col(d) * scale;
    out.sdA = bandA.sd().col(d) * scale;
    out.sdB = bandB.sd().col(d) * scale;
    out.difference = out.meanA - out.meanB;
    out.t.resize(U);
    out.pValue.resize(U);
    for (Eigen::Index u = 0; u < U; ++u) {
      const auto r = WelchTest::compute(out.meanA(u), out.sdA(u) * out.sdA(u), nA, out.meanB(u),
                                        out.sdB(u) * out.sdB(u), nB);
      out.t(u) = r.t;
      out.pValue(u) = r.pValue;
    }
    out.significant = WelchTest::benjaminiHochberg(out.pValue, options_.alpha);
    out.rmsDifference = std::sqrt(out.difference.squaredNorm() / double(U));
    Eigen::Index arg;
    out.maxAbsDifference = out.difference.cwiseAbs().maxCoeff(&arg);
    out.maxDifferencePhase = double(arg) / double(U);
    out.rangeA = out.meanA.maxCoeff() - out.meanA.minCoeff();
    out.rangeB = out.meanB.maxCoeff() - out.meanB.minCoeff();
    out.significantShare = out.significant.cast<double>().mean();
  }
  std::map<std::string, std::pair<double, std::pair<double, int>>> limbs;  // sum rms², sum share, count
  std::vector<std::string> order;
  for (const Dimension& d : dimensions_) {
    if (!limbs.count(d.limb)) order.push_back(d.limb);
    auto& acc = limbs[d.limb];
    acc.first += d.rmsDifference * d.rmsDifference;
    acc.second.first += d.significantShare;
    acc.second.second += 1;
  }
  for (const std::string& name : order) {
    const auto& acc = limbs[name];
    ranking_.push_back({name, std::sqrt(acc.first / acc.second.second), acc.second.first / acc.second.second});
  }
  std::stable_sort(ranking_.begin(), ranking_.end(),
                   [](const Limb& a, const Limb& b) { return a.rmsDifference > b.rmsDifference; });
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
