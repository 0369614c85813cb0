/// @file Internal: the module's thread count and a GEMM helper that splits work over threads.
#pragma once

#include "drqn/rl/tensor.hpp"

#include <omp.h>

#include <algorithm>
#include <type_traits>

namespace drqn::rl::detail {

/// Per-thread switch that keeps every kernel of this thread sequential (the batch-1 action
/// path: a parallel region costs more than the work, and on a busy machine much more).
inline int& sequentialDepth() {
  static thread_local int depth = 0;
  return depth;
}
/// RAII: kernels called while it lives run on the calling thread only.
struct SequentialScope {
  SequentialScope() { ++sequentialDepth(); }
  ~SequentialScope() { --sequentialDepth(); }
  SequentialScope(const SequentialScope&) = delete;
  SequentialScope& operator=(const SequentialScope&) = delete;
};

/// True when the caller may open a parallel region (more than one thread configured, not
/// already inside one, no SequentialScope active).
inline bool mayParallelize() { return threads() > 1 && !omp_in_parallel() && sequentialDepth() == 0; }

/// dst = a·b (or dst += a·b). Eigen's own threading is switched off in this module (its
/// parallel GEMM allocates on every call); large products are split here by columns (or rows)
/// of dst over the module's threads, each part a sequential Eigen GEMM.
template <typename Dst, typename A, typename B>
void gemm(Dst&& dst, const A& a, const B& b, bool accumulate = false) {
  const Eigen::Index m = dst.rows(), n = dst.cols(), k = a.cols();
  using AType = std::decay_t<A>;
  if constexpr (std::is_same_v<AType, Eigen::Matrix<typename AType::Scalar, Eigen::Dynamic, Eigen::Dynamic>>) {
    // Few columns (batch-1 acting): one streaming pass over the column-major a, instead of
    // Eigen's GEMM that first packs all of a (three passes over a weight matrix of megabytes).
    // Memory-bound and run on one thread: a parallel region per product costs more than it
    // saves once the machine is busy (a descheduled worker stalls the whole region).
    if (n <= 4 && m >= 64) {
      if (!accumulate) dst.setZero();
      Eigen::Index p = 0;
      for (; p + 4 <= k; p += 4) {  // four columns of a per pass over dst
        const auto c0 = a.col(p), c1 = a.col(p + 1), c2 = a.col(p + 2), c3 = a.col(p + 3);
        for (Eigen::Index j = 0; j < n; ++j)
          dst.col(j) += c0 * b(p, j) + c1 * b(p + 1, j) + c2 * b(p + 2, j) + c3 * b(p + 3, j);
      }
      for (; p < k; ++p)
        for (Eigen::Index j = 0; j < n; ++j) dst.col(j) += a.col(p) * b(p, j);
      return;
    }
  }
  const double flops = 2.0 * static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k);
  const int nt = threads();
  if (flops > 8e6 && mayParallelize()) {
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
