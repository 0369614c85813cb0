#include "knn_kernels.hpp"

// GCC 12's AVX-512 intrinsics fill their unused pass-through operand with a self-initialised
// variable (_mm512_undefined_*), which -Wuninitialized reports inside the header once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace drqn::pointcloud::detail {
namespace {

// The squared distance in the order every path uses (x, then y, then z; no fused multiply-add).
inline float squaredDistance(float px, float py, float pz, float x, float y, float z) {
  const float dx = px - x, dy = py - y, dz = pz - z;
  float r = dx * dx;
  r += dy * dy;
  r += dz * dz;
  return r;
}

void squaredDistancesScalar(const float* cx, const float* cy, const float* cz, std::size_t m,
                            float px, float py, float pz, float* d2) {
  for (std::size_t i = 0; i < m; ++i) d2[i] = squaredDistance(px, py, pz, cx[i], cy[i], cz[i]);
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

__attribute__((target("avx512f"))) inline std::size_t countAtMost512(const std::int32_t* w,
                                                                     std::size_t blocks,
                                                                     std::int32_t x) {
  const __m512i vx = _mm512_set1_epi32(x);
  std::size_t c = 0;
  for (std::size_t b = 0; b < blocks; ++b)
    c += static_cast<std::size_t>(__builtin_popcount(_mm512_cmple_epi32_mask(_mm512_load_si512(w + 16 * b), vx)));
  return c;
}

// Sum of sqrt over the lanes of w where keep is set, in double.
__attribute__((target("avx512f"))) inline __m512d addSqrt512(__m512d acc, __m512 x) {
  acc = _mm512_add_pd(acc, _mm512_sqrt_pd(_mm512_cvtps_pd(_mm512_castps512_ps256(x))));
  return _mm512_add_pd(
      acc, _mm512_sqrt_pd(_mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(x), 1)))));
}

// Few extra values (n - k <= 16, the caller's threshold keeps a few more than k): drop the
// largest one at a time. Otherwise find the k-th smallest by a binary search on the bit
// patterns (non-negative floats order as their bits). Then the sum of sqrt over the values
// below it plus its ties, in double lanes.
__attribute__((target("avx512f"))) double sumSqrtSmallest512(const float* v, std::size_t n,
                                                             std::size_t k, float* kth) {
  if (n > 1024) return sumSqrtSmallestScalar(v, n, k, kth);
  alignas(64) float w[1024 + 16];
  const std::size_t blocks = (n + 15) / 16;
  std::memcpy(w, v, n * sizeof(float));
  __m512d acc = _mm512_setzero_pd();
  if (n - k <= 16) {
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
    const __m512 zero = _mm512_setzero_ps();
    for (std::size_t b = 0; b < blocks; ++b) acc = addSqrt512(acc, _mm512_max_ps(_mm512_load_ps(w + 16 * b), zero));
    return _mm512_reduce_add_pd(acc);
  }
  std::int32_t bits[1024 + 16];
  std::memcpy(bits, w, n * sizeof(float));
  for (std::size_t i = n; i < blocks * 16; ++i) bits[i] = 0x7f800000;  // +inf: above every value
  std::int32_t lo = 0, hi = 0;  // smallest x with countAtMost(x) >= k lies in [lo, hi]
  for (std::size_t i = 0; i < n; ++i) hi = std::max(hi, bits[i]);
  while (lo < hi) {
    const std::int32_t mid = lo + (hi - lo) / 2;
    if (countAtMost512(bits, blocks, mid) >= k) hi = mid; else lo = mid + 1;
  }
  float x;
  std::memcpy(&x, &lo, sizeof x);
  *kth = x;
  const __m512i vx = _mm512_set1_epi32(lo);
  std::size_t below = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const __m512i wi = _mm512_loadu_si512(bits + 16 * b);
    const __mmask16 lt = _mm512_cmplt_epi32_mask(wi, vx);
    below += static_cast<std::size_t>(__builtin_popcount(lt));
    acc = addSqrt512(acc, _mm512_maskz_mov_ps(lt, _mm512_castsi512_ps(wi)));  // others -> sqrt(0)
  }
  return _mm512_reduce_add_pd(acc) + static_cast<double>(k - below) * std::sqrt(static_cast<double>(x));
}

void countAtMostManyScalar(const float* d2, std::size_t m, const float* t, std::size_t* counts) {
  for (int j = 0; j < 8; ++j) counts[j] = 0;
  for (std::size_t i = 0; i < m; ++i)
    for (int j = 0; j < 8; ++j) counts[j] += d2[i] <= t[j];
}

__attribute__((target("avx512f"))) inline std::int32_t sumLanes512(__m512i a) {
  a = _mm512_add_epi32(a, _mm512_shuffle_i64x2(a, a, 0x4e));  // swap the 256-bit halves
  a = _mm512_add_epi32(a, _mm512_shuffle_i64x2(a, a, 0xb1));  // swap 128-bit quarters
  a = _mm512_add_epi32(a, _mm512_shuffle_epi32(a, static_cast<_MM_PERM_ENUM>(0x4e)));
  a = _mm512_add_epi32(a, _mm512_shuffle_epi32(a, static_cast<_MM_PERM_ENUM>(0xb1)));
  return _mm_cvtsi128_si32(_mm512_castsi512_si128(a));
}

// One 32-bit counter per lane and threshold (no mask-to-integer moves in the loop), summed
// across the lanes at the end.
__attribute__((target("avx512f"))) void countAtMostMany512(const float* d2, std::size_t m,
                                                           const float* t, std::size_t* counts) {
  const __m512 t0 = _mm512_set1_ps(t[0]), t1 = _mm512_set1_ps(t[1]), t2 = _mm512_set1_ps(t[2]),
               t3 = _mm512_set1_ps(t[3]), t4 = _mm512_set1_ps(t[4]), t5 = _mm512_set1_ps(t[5]),
               t6 = _mm512_set1_ps(t[6]), t7 = _mm512_set1_ps(t[7]);
  const __m512i one = _mm512_set1_epi32(1);
  __m512i c0 = _mm512_setzero_si512(), c1 = c0, c2 = c0, c3 = c0, c4 = c0, c5 = c0, c6 = c0, c7 = c0;
  const auto count = [&](const __m512 v, __mmask16 lanes) __attribute__((always_inline, target("avx512f"))) {
    c0 = _mm512_mask_add_epi32(c0, _mm512_mask_cmp_ps_mask(lanes, v, t0, _CMP_LE_OQ), c0, one);
    c1 = _mm512_mask_add_epi32(c1, _mm512_mask_cmp_ps_mask(lanes, v, t1, _CMP_LE_OQ), c1, one);
    c2 = _mm512_mask_add_epi32(c2, _mm512_mask_cmp_ps_mask(lanes, v, t2, _CMP_LE_OQ), c2, one);
    c3 = _mm512_mask_add_epi32(c3, _mm512_mask_cmp_ps_mask(lanes, v, t3, _CMP_LE_OQ), c3, one);
    c4 = _mm512_mask_add_epi32(c4, _mm512_mask_cmp_ps_mask(lanes, v, t4, _CMP_LE_OQ), c4, one);
    c5 = _mm512_mask_add_epi32(c5, _mm512_mask_cmp_ps_mask(lanes, v, t5, _CMP_LE_OQ), c5, one);
    c6 = _mm512_mask_add_epi32(c6, _mm512_mask_cmp_ps_mask(lanes, v, t6, _CMP_LE_OQ), c6, one);
    c7 = _mm512_mask_add_epi32(c7, _mm512_mask_cmp_ps_mask(lanes, v, t7, _CMP_LE_OQ), c7, one);
  };
  std::size_t i = 0;
  for (; i + 16 <= m; i += 16) count(_mm512_loadu_ps(d2 + i), static_cast<__mmask16>(0xffff));
  if (i < m) {
    const auto lanes = static_cast<__mmask16>((1u << (m - i)) - 1u);
    count(_mm512_maskz_loadu_ps(lanes, d2 + i), lanes);
  }
  const __m512i c[8] = {c0, c1, c2, c3, c4, c5, c6, c7};
  for (int j = 0; j < 8; ++j) counts[j] = static_cast<std::size_t>(sumLanes512(c[j]));
}

std::size_t distancesAtMostScalar(const float* cx, const float* cy, const float* cz,
                                  std::size_t m, float px, float py, float pz, float t,
                                  float* out) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const float r = squaredDistance(px, py, pz, cx[i], cy[i], cz[i]);
    out[kept] = r;
    kept += r <= t;
  }
  return kept;
}

// Distances, comparison and compaction in registers; each block's compressed vector is stored
// whole at the end of the kept values (a compressing store to memory is much slower).
// One block of 16 candidates (the lanes set) of distancesAtMost512.
__attribute__((target("avx512f"), always_inline)) inline std::size_t distancesBlock512(
    const float* cx, const float* cy, const float* cz, __mmask16 lanes, __m512 qx, __m512 qy,
    __m512 qz, __m512 vt, float* out) {
  const __m512 dx = _mm512_sub_ps(qx, _mm512_maskz_loadu_ps(lanes, cx));
  const __m512 dy = _mm512_sub_ps(qy, _mm512_maskz_loadu_ps(lanes, cy));
  const __m512 dz = _mm512_sub_ps(qz, _mm512_maskz_loadu_ps(lanes, cz));
  __m512 r = _mm512_mul_ps(dx, dx);
  r = _mm512_add_ps(r, _mm512_mul_ps(dy, dy));
  r = _mm512_add_ps(r, _mm512_mul_ps(dz, dz));
  const __mmask16 keep = _mm512_mask_cmp_ps_mask(lanes, r, vt, _CMP_LE_OQ);
  _mm512_storeu_ps(out, _mm512_maskz_compress_ps(keep, r));
  return static_cast<std::size_t>(__builtin_popcount(keep));
}

__attribute__((target("avx512f"))) std::size_t distancesAtMost512(
    const float* cx, const float* cy, const float* cz, std::size_t m, float px, float py,
    float pz, float t, float* out) {
  const __m512 qx = _mm512_set1_ps(px), qy = _mm512_set1_ps(py), qz = _mm512_set1_ps(pz);
  const __m512 vt = _mm512_set1_ps(t);
  std::size_t kept = 0, i = 0;
  for (; i + 16 <= m; i += 16) {
    kept += distancesBlock512(cx + i, cy + i, cz + i, static_cast<__mmask16>(0xffff), qx, qy, qz,
                              vt, out + kept);
  }
  if (i < m) {
    kept += distancesBlock512(cx + i, cy + i, cz + i, static_cast<__mmask16>((1u << (m - i)) - 1u),
                              qx, qy, qz, vt, out + kept);
  }
  return kept;
}

// Splits v[0, n) into the values <= lo (to a) and those in (lo, hi] (to b), in order.
void splitScalar(const float* v, std::size_t n, float lo, float hi, float* a, std::size_t* na,
                 float* b, std::size_t* nb) {
  std::size_t ca = 0, cb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    a[ca] = v[i];
    b[cb] = v[i];
    ca += v[i] <= lo;
    cb += v[i] > lo && v[i] <= hi;
  }
  *na = ca, *nb = cb;
}

__attribute__((target("avx512f"))) void split512(const float* v, std::size_t n, float lo,
                                                 float hi, float* a, std::size_t* na, float* b,
                                                 std::size_t* nb) {
  const __m512 vlo = _mm512_set1_ps(lo), vhi = _mm512_set1_ps(hi);
  std::size_t ca = 0, cb = 0;
  // Whole compressed vectors are stored: a and b have 16 floats of room past their values,
  // and with v == b each store ends before the first value not yet loaded.
  const auto split = [&](const __m512 x, __mmask16 lanes) __attribute__((always_inline, target("avx512f"))) {
    const __mmask16 in_a = _mm512_mask_cmp_ps_mask(lanes, x, vlo, _CMP_LE_OQ);
    const __mmask16 in_b = _mm512_mask_cmp_ps_mask(lanes & ~in_a, x, vhi, _CMP_LE_OQ);
    _mm512_storeu_ps(a + ca, _mm512_maskz_compress_ps(in_a, x));
    _mm512_storeu_ps(b + cb, _mm512_maskz_compress_ps(in_b, x));
    ca += static_cast<std::size_t>(__builtin_popcount(in_a));
    cb += static_cast<std::size_t>(__builtin_popcount(in_b));
  };
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) split(_mm512_loadu_ps(v + i), static_cast<__mmask16>(0xffff));
  if (i < n) {
    const auto lanes = static_cast<__mmask16>((1u << (n - i)) - 1u);
    split(_mm512_maskz_loadu_ps(lanes, v + i), lanes);
  }
  *na = ca, *nb = cb;
}

// Sum of sqrt over all of v[0, n), in double lanes.
__attribute__((target("avx512f"))) double sumSqrtAll512(const float* v, std::size_t n) {
  __m512d acc = _mm512_setzero_pd();
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) acc = addSqrt512(acc, _mm512_loadu_ps(v + i));
  if (i < n) acc = addSqrt512(acc, _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << (n - i)) - 1u), v + i));  // padding: sqrt(0)
  alignas(64) double lane[8];
  _mm512_store_pd(lane, acc);
  return ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
}

bool kAvx512 = __builtin_cpu_supports("avx512f");

}  // namespace

void squaredDistances(const float* cx, const float* cy, const float* cz, std::size_t m, float px,
                      float py, float pz, float* d2) {
  if (kAvx512) {
    squaredDistances512(cx, cy, cz, m, px, py, pz, d2);
  } else {
    squaredDistancesScalar(cx, cy, cz, m, px, py, pz, d2);
  }
}

void countAtMostMany(const float* d2, std::size_t m, const float* t, std::size_t* counts) {
  if (kAvx512) {
    countAtMostMany512(d2, m, t, counts);
  } else {
    countAtMostManyScalar(d2, m, t, counts);
  }
}

double sumSqrtSmallest(const float* v, std::size_t n, std::size_t k, float* kth) {
  return kAvx512 ? sumSqrtSmallest512(v, n, k, kth) : sumSqrtSmallestScalar(v, n, k, kth);
}

std::size_t distancesAtMost(const float* cx, const float* cy, const float* cz, std::size_t m,
                            float px, float py, float pz, float t, float* out) {
  return kAvx512 ? distancesAtMost512(cx, cy, cz, m, px, py, pz, t, out)
                 : distancesAtMostScalar(cx, cy, cz, m, px, py, pz, t, out);
}

double sumSqrtSmallestBracketed(const float* v, std::size_t n, std::size_t k, float lo, float hi,
                                float* scratch, float* kth) {
  float* a = scratch;           // values <= lo of the current pass: all among the k smallest
  float* b = scratch + n + 16;  // values in (lo, hi]: the k-th smallest is one of them
  const float* src = v;
  std::size_t m = n, need = k;
  double sum = 0.0;
  for (int pass = 0;; ++pass) {
    std::size_t na = 0, nb = 0;
    if (kAvx512) {
      split512(src, m, lo, hi, a, &na, b, &nb);  // in place from the second pass on
      sum += sumSqrtAll512(a, na);
    } else {
      splitScalar(src, m, lo, hi, a, &na, b, &nb);
      for (std::size_t i = 0; i < na; ++i) sum += std::sqrt(static_cast<double>(a[i]));
    }
    need -= na;
    if (need == nb) {
      float top = b[0];
      for (std::size_t i = 0; i < nb; ++i) sum += std::sqrt(static_cast<double>(b[i])), top = std::max(top, b[i]);
      *kth = top;
      return sum;
    }
    if (nb <= 8) {
      // An 8-input sorting network (19 compare-exchanges, no data-dependent branches).
      float x[8];
      std::fill(x, x + 8, std::numeric_limits<float>::infinity());
      std::copy(b, b + nb, x);
      static constexpr int kNet[19][2] = {{0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6},
                                          {3, 7}, {0, 1}, {2, 3}, {4, 5}, {6, 7}, {2, 4}, {3, 5},
                                          {1, 4}, {3, 6}, {1, 2}, {3, 4}, {5, 6}};
      for (const auto& c : kNet) {
        const float lo_v = std::min(x[c[0]], x[c[1]]), hi_v = std::max(x[c[0]], x[c[1]]);
        x[c[0]] = lo_v, x[c[1]] = hi_v;
      }
      for (std::size_t i = 0; i < need; ++i) sum += std::sqrt(static_cast<double>(x[i]));
      *kth = x[need - 1];
      return sum;
    }
    if (pass == 3) return sum + sumSqrtSmallest(b, nb, need, kth);  // e.g. many ties
    // Narrow the bracket: eight even steps across (lo, hi], counted in one pass over b.
    const float from = std::max(lo, 0.f), step = (hi - from) * 0.125f;
    float rungs[8];
    for (int r = 0; r < 7; ++r) rungs[r] = from + step * static_cast<float>(r + 1);
    rungs[7] = hi;
    std::size_t counts[8];
    countAtMostMany(b, nb, rungs, counts);
    int r = 0;
    while (r < 7 && counts[r] < need) ++r;
    if (r > 0) lo = rungs[r - 1];
    hi = rungs[r];
    src = b, m = nb;
  }
}

bool usingAvx512() { return kAvx512; }

void setVectorKernels(bool enabled) { kAvx512 = enabled && __builtin_cpu_supports("avx512f"); }

}  // namespace drqn::pointcloud::detail
