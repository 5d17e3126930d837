#pragma once
// Synthetic gait for the aSpace tests: n posture values driven by three harmonics of the cycle
// phase τ (rank-6 signal) plus small noise; strides are sampled at 30 Hz with a chosen duration
// and a monotone time warp τ = w(p), so that speed and timing changes are known exactly.
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "aspace/analysis/Stride.h"

namespace aspace::testing {

struct SyntheticGait {
  int n = 16;
  Eigen::VectorXd offset;
  Eigen::MatrixXd coeff;  // n x 6: cos/sin of harmonics 1..3
  explicit SyntheticGait(int dims = 16, unsigned seed = 7) : n(dims) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    offset.resize(n);
    coeff.resize(n, 6);
    for (int d = 0; d < n; ++d) {
      offset(d) = 0.2 * g(rng);
      for (int h = 0; h < 6; ++h) coeff(d, h) = g(rng) * 0.3 / (1 + h / 2);
    }
  }
  Eigen::VectorXd posture(double tau) const {
    Eigen::VectorXd basis(6);
    for (int h = 0; h < 3; ++h) {
      basis(2 * h) = std::cos(2 * M_PI * (h + 1) * tau);
      basis(2 * h + 1) = std::sin(2 * M_PI * (h + 1) * tau);
    }
    return offset + coeff * basis;
  }
  /// Warp family: τ = p + eps sin(2πp) / (2π) + shift, monotone for |eps| < 1.
  static double warp(double p, double eps) { return p + eps * std::sin(2 * M_PI * p) / (2 * M_PI); }
  /// One stride of duration seconds at 30 Hz (both foot strikes included), warped by eps.
  analysis::Stride stride(double seconds, double eps, double noise = 1e-3, unsigned seed = 1,
                          const char* source = "synthetic") const {
    const int F = static_cast<int>(std::lround(seconds * 30.0)) + 1;
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, noise);
    analysis::Stride s;
    s.postures.resize(F, n);
    s.valid = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(F, true);
    s.source = source;
    for (int f = 0; f < F; ++f) {
      const double p = static_cast<double>(f) / (F - 1);
      Eigen::VectorXd x = posture(warp(p, eps));
      for (int d = 0; d < n; ++d) x(d) += noise > 0 ? g(rng) : 0.0;
      s.postures.row(f) = x.transpose();
    }
    return s;
  }
  /// A training set: count strides with durations and warps varying around 1.1 s.
  std::vector<analysis::Stride> strides(int count, unsigned seed = 3) const {
    std::vector<analysis::Stride> out;
    for (int i = 0; i < count; ++i) {
      const double seconds = 1.0 + 0.2 * std::fmod(0.37 * i, 1.0);
      const double eps = 0.3 * std::sin(1.7 * i);
      out.push_back(stride(seconds, eps, 1e-3, seed + i));
    }
    return out;
  }
};

}  // namespace aspace::testing
