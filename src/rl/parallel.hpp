/// @file Internal: the module's thread count and a GEMM helper that splits work over threads.
#pragma once

#include "drqn/rl/tensor.hpp"

#include <omp.h>

#include <algorithm>

namespace drqn::rl::detail {

/// True when the caller may open a parallel region (more than one thread configured and not
/// already inside one).
inline bool mayParallelize() { return threads() > 1 && !omp_in_parallel(); }

/// dst = a·b (or dst += a·b). Eigen's own threading is switched off in this module (its
/// parallel GEMM allocates on every call); large products are split here by columns (or rows)
/// of dst over the module's threads, each part a sequential Eigen GEMM.
template <typename Dst, typename A, typename B>
void gemm(Dst&& dst, const A& a, const B& b, bool accumulate = false) {
  const Eigen::Index m = dst.rows(), n = dst.cols(), k = a.cols();
  const double flops = 2.0 * static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k);
  const int nt = threads();
  if (nt > 1 && flops > 8e6 && !omp_in_parallel()) {
    const bool by_cols = n >= 64 * nt || n >= m;
#pragma omp parallel num_threads(nt)
    {
      const Eigen::Index parts = omp_get_num_threads();
      const Eigen::Index t = omp_get_thread_num();
      const Eigen::Index total = by_cols ? n : m;
      // boundaries on multiples of 16 so that every part keeps full SIMD packets
      auto edge = [&](Eigen::Index i) {
        Eigen::Index e = (total * i / parts + 8) / 16 * 16;
        return i == parts ? total : std::min(e, total);
      };
      const Eigen::Index b0 = edge(t), b1 = edge(t + 1);
      if (b1 > b0) {
        if (by_cols) {
          if (accumulate)
            dst.middleCols(b0, b1 - b0).noalias() += a * b.middleCols(b0, b1 - b0);
          else
            dst.middleCols(b0, b1 - b0).noalias() = a * b.middleCols(b0, b1 - b0);
        } else {
          if (accumulate)
            dst.middleRows(b0, b1 - b0).noalias() += a.middleRows(b0, b1 - b0) * b;
          else
            dst.middleRows(b0, b1 - b0).noalias() = a.middleRows(b0, b1 - b0) * b;
        }
      }
    }
    return;
  }
  if (accumulate)
    dst.noalias() += a * b;
  else
    dst.noalias() = a * b;
}

}  // namespace drqn::rl::detail
