#include "knn_kernels.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace drqn::pointcloud::detail {
namespace {

void squaredDistancesScalar(const float* cx, const float* cy, const float* cz, std::size_t m,
                            float px, float py, float pz, float* d2) {
  for (std::size_t i = 0; i < m; ++i) {
    const float dx = px - cx[i], dy = py - cy[i], dz = pz - cz[i];
    float r = dx * dx;
    r += dy * dy;
    r += dz * dz;
    d2[i] = r;
  }
}

std::size_t keepBelowScalar(const float* d2, std::size_t m, float t, float* out) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < m; ++i) {
    out[kept] = d2[i];
    kept += d2[i] <= t;
  }
  return kept;
}

__attribute__((target("avx512f"))) void squaredDistances512(const float* cx, const float* cy,
                                                             const float* cz, std::size_t m,
                                                             float px, float py, float pz,
                                                             float* d2) {
  const __m512 qx = _mm512_set1_ps(px), qy = _mm512_set1_ps(py), qz = _mm512_set1_ps(pz);
  std::size_t i = 0;
  for (; i + 16 <= m; i += 16) {
    const __m512 dx = _mm512_sub_ps(qx, _mm512_loadu_ps(cx + i));
    const __m512 dy = _mm512_sub_ps(qy, _mm512_loadu_ps(cy + i));
    const __m512 dz = _mm512_sub_ps(qz, _mm512_loadu_ps(cz + i));
    // Separate multiplies and adds: the same rounding as the scalar reference.
    __m512 r = _mm512_mul_ps(dx, dx);
    r = _mm512_add_ps(r, _mm512_mul_ps(dy, dy));
    r = _mm512_add_ps(r, _mm512_mul_ps(dz, dz));
    _mm512_storeu_ps(d2 + i, r);
  }
  if (i < m) squaredDistancesScalar(cx + i, cy + i, cz + i, m - i, px, py, pz, d2 + i);
}

__attribute__((target("avx512f"))) std::size_t keepBelow512(const float* d2, std::size_t m,
                                                             float t, float* out) {
  const __m512 vt = _mm512_set1_ps(t);
  std::size_t kept = 0, i = 0;
  for (; i + 16 <= m; i += 16) {
    const __m512 v = _mm512_loadu_ps(d2 + i);
    const __mmask16 keep = _mm512_cmp_ps_mask(v, vt, _CMP_LE_OQ);
    _mm512_mask_compressstoreu_ps(out + kept, keep, v);
    kept += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  if (i < m) kept += keepBelowScalar(d2 + i, m - i, t, out + kept);
  return kept;
}

double sumSqrtSmallestScalar(const float* v, std::size_t n, std::size_t k, float* kth) {
  thread_local std::vector<float> tmp;
  tmp.assign(v, v + n);
  std::nth_element(tmp.begin(), tmp.begin() + (k - 1), tmp.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < k; ++i) sum += std::sqrt(static_cast<double>(tmp[i]));
  *kth = tmp[k - 1];
  return sum;
}

__attribute__((target("avx512f"))) inline float maxOf512(const float* w, std::size_t blocks) {
  __m512 m = _mm512_load_ps(w);
  for (std::size_t b = 1; b < blocks; ++b) m = _mm512_max_ps(m, _mm512_load_ps(w + 16 * b));
  return _mm512_reduce_max_ps(m);
}

// Drops the (n - k) largest values one at a time (n - k is small: the caller's threshold keeps
// a few more than k), then sums sqrt of the rest in double lanes.
__attribute__((target("avx512f"))) double sumSqrtSmallest512(const float* v, std::size_t n,
                                                             std::size_t k, float* kth) {
  if (n - k > 24 || n > 1024) return sumSqrtSmallestScalar(v, n, k, kth);
  alignas(64) float w[1024 + 16];
  const std::size_t blocks = (n + 15) / 16;
  std::memcpy(w, v, n * sizeof(float));
  for (std::size_t i = n; i < blocks * 16; ++i) w[i] = -1.0f;  // padding: never a maximum
  for (std::size_t r = 0; r < n - k; ++r) {
    const __m512 vm = _mm512_set1_ps(maxOf512(w, blocks));
    for (std::size_t b = 0;; ++b) {
      const __mmask16 hit = _mm512_cmp_ps_mask(_mm512_load_ps(w + 16 * b), vm, _CMP_EQ_OQ);
      if (hit) {
        w[16 * b + static_cast<std::size_t>(__builtin_ctz(hit))] = -1.0f;
        break;
      }
    }
  }
  *kth = maxOf512(w, blocks);
  __m512d acc = _mm512_setzero_pd();
  const __m512 zero = _mm512_setzero_ps();
  for (std::size_t b = 0; b < blocks; ++b) {
    const __m512 x = _mm512_max_ps(_mm512_load_ps(w + 16 * b), zero);  // removed -> sqrt(0)
    acc = _mm512_add_pd(acc, _mm512_sqrt_pd(_mm512_cvtps_pd(_mm512_castps512_ps256(x))));
    acc = _mm512_add_pd(
        acc, _mm512_sqrt_pd(_mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(x), 1)))));
  }
  return _mm512_reduce_add_pd(acc);
}

const bool kAvx512 = __builtin_cpu_supports("avx512f");

}  // namespace

void squaredDistances(const float* cx, const float* cy, const float* cz, std::size_t m, float px,
                      float py, float pz, float* d2) {
  if (kAvx512) {
    squaredDistances512(cx, cy, cz, m, px, py, pz, d2);
  } else {
    squaredDistancesScalar(cx, cy, cz, m, px, py, pz, d2);
  }
}

std::size_t keepBelow(const float* d2, std::size_t m, float t, float* out) {
  return kAvx512 ? keepBelow512(d2, m, t, out) : keepBelowScalar(d2, m, t, out);
}

double sumSqrtSmallest(const float* v, std::size_t n, std::size_t k, float* kth) {
  return kAvx512 ? sumSqrtSmallest512(v, n, k, kth) : sumSqrtSmallestScalar(v, n, k, kth);
}

bool usingAvx512() { return kAvx512; }

}  // namespace drqn::pointcloud::detail
