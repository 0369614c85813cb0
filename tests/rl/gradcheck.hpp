/// @file Test helpers: central-difference gradient checks in double.
#pragma once

#include "drqn/rl/tensor.hpp"

#include <cmath>
#include <functional>
#include <vector>

namespace drqn::rl::test {

using Md = Matrix<double>;

/// Random matrix with entries uniform in [−scale, scale], seeded.
inline Md randomMatrix(Eigen::Index r, Eigen::Index c, Rng& rng, double scale = 1.0) {
  Md m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = scale * (2.0 * rng.uniform() - 1.0);
  return m;
}

/// Relative error ‖a − n‖ / (‖a‖ + ‖n‖) between analytic and numeric gradients.
inline double relativeError(const Md& analytic, const Md& numeric) {
  const double denom = analytic.norm() + numeric.norm();
  if (denom < 1e-12) return 0.0;
  return (analytic - numeric).norm() / denom;
}

/// Numeric gradient of `loss` w.r.t. the entries of `x` (all, or `max_entries` sampled with
/// `rng`); the analytic gradient restricted to the same entries is returned in `analytic_out`.
inline double checkGradient(Md& x, const Md& analytic, const std::function<double()>& loss, Rng& rng,
                            int max_entries = -1, double eps = 1e-6) {
  std::vector<Eigen::Index> idx;
  if (max_entries < 0 || max_entries >= x.size()) {
    for (Eigen::Index i = 0; i < x.size(); ++i) idx.push_back(i);
  } else {
    for (int k = 0; k < max_entries; ++k) idx.push_back(static_cast<Eigen::Index>(rng.uniformInt(x.size())));
  }
  Md a(static_cast<Eigen::Index>(idx.size()), 1), n(static_cast<Eigen::Index>(idx.size()), 1);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    double& v = x.data()[idx[k]];
    const double orig = v;
    v = orig + eps;
    const double lp = loss();
    v = orig - eps;
    const double lm = loss();
    v = orig;
    n(static_cast<Eigen::Index>(k)) = (lp - lm) / (2 * eps);
    a(static_cast<Eigen::Index>(k)) = analytic.data()[idx[k]];
  }
  return relativeError(a, n);
}

}  // namespace drqn::rl::test
