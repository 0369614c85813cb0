/// @file knn_kernels.hpp  Vector kernels of the neighbour search (internal). Plain floats only:
/// the AVX-512 variants live in their own translation unit, which includes no PCL or Eigen
/// header, and are chosen at run time when the CPU has them.
#pragma once

#include <cstddef>

namespace drqn::pointcloud::detail {

/// d2[i] = squared distance of (px, py, pz) to candidate i, rounded exactly as FLANN's
/// L2_Simple<float>: ((dx*dx + dy*dy) + dz*dz), no fused multiply-add.
void squaredDistances(const float* cx, const float* cy, const float* cz, std::size_t m, float px,
                      float py, float pz, float* d2);

/// The squared distances (rounded as squaredDistances) of (px, py, pz) to the candidates
/// [0, m) that are <= t, written to out in candidate order; returns how many. out: room for
/// m + 16 floats (the values past the count are scratch).
std::size_t distancesAtMost(const float* cx, const float* cy, const float* cz, std::size_t m,
                            float px, float py, float pz, float t, float* out);

/// counts[j] = number of values of d2[0, m) that are <= t[j], for the 8 thresholds t[0..7].
void countAtMostMany(const float* d2, std::size_t m, const float* t, std::size_t* counts);

/// Sum of sqrt(v) over the k smallest of v[0, n) (k <= n; ties at the k-th value counted k
/// times in all), in double; `kth` receives the k-th smallest value.
double sumSqrtSmallest(const float* v, std::size_t n, std::size_t k, float* kth);

/// sumSqrtSmallest given a bracket of the k-th smallest: fewer than k values of v[0, n) are
/// <= lo and at least k are <= hi (lo < hi; lo < 0 when there is no lower bound). Only the
/// values in (lo, hi] are selected among. scratch: room for 2n + 32 floats.
double sumSqrtSmallestBracketed(const float* v, std::size_t n, std::size_t k, float lo, float hi,
                                float* scratch, float* kth);

/// True when the AVX-512 variants are in use on this CPU.
bool usingAvx512();

/// Tests: false selects the scalar kernels, true the AVX-512 ones where the CPU has them.
/// Not thread-safe; call it before any filtering.
void setVectorKernels(bool enabled);

}  // namespace drqn::pointcloud::detail
