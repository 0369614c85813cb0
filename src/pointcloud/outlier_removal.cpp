#include "drqn/pointcloud/outlier_removal.hpp"

#include "knn_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

namespace drqn::pointcloud {
namespace {

// A run of candidates contiguous in memory: one (y, z) row of grid cells, or a gathered block.
struct Span {
  const float* x;
  const float* y;
  const float* z;
  std::size_t n;
};

std::vector<Span>& rowScratch() {
  thread_local std::vector<Span> rows;
  return rows;
}

// Distance from p to the nearest face of the cell box [lo, hi] of an n[0] x n[1] x n[2] grid
// that is not a face of the whole grid (nothing lies beyond those); max() when there is none.
float boxReach(const float p[3], const int lo[3], const int hi[3], const int n[3],
               const float origin[3], float cell) {
  float reach = std::numeric_limits<float>::max();
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > 0) reach = std::min(reach, p[a] - (origin[a] + static_cast<float>(lo[a]) * cell));
    if (hi[a] < n[a] - 1) reach = std::min(reach, origin[a] + static_cast<float>(hi[a] + 1) * cell - p[a]);
  }
  return std::max(0.f, reach);
}

// The non-empty (y, z) rows of the cells [lo, hi] (inclusive, per axis) of a grid whose points
// are sorted by cell, x fastest, as spans of the sorted arrays; returns their point count.
std::size_t boxRows(const std::vector<std::uint32_t>& cell_start, const std::vector<float>& xs,
                    const std::vector<float>& ys, const std::vector<float>& zs, int nx, int ny,
                    const int lo[3], const int hi[3], std::vector<Span>& rows) {
  rows.clear();
  std::size_t total = 0;
  const std::size_t stride_z = static_cast<std::size_t>(nx) * ny;
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const std::size_t row = static_cast<std::size_t>(z) * stride_z + static_cast<std::size_t>(y) * nx;
      const std::uint32_t b = cell_start[row + lo[0]], e = cell_start[row + hi[0] + 1];
      if (b == e) continue;
      rows.push_back({xs.data() + b, ys.data() + b, zs.data() + b, e - b});
      total += e - b;
    }
  }
  return total;
}

// Sum of sqrt of the `want` smallest squared distances from (px, py, pz) to the m >= want
// candidates of the spans, in double; `kth` receives the want-th smallest. t: the first
// threshold tried, grown until at least `want` candidates are within it. small, scratch: work
// buffers.
double nearestSqrtSum(const Span* spans, std::size_t count, std::size_t m, float px, float py,
                      float pz, std::size_t want, float t, std::vector<float>& small,
                      std::vector<float>& scratch, float* kth) {
  if (small.size() < m + 16) small.resize(m + 16);  // grown only: no refill per query
  if (!(t > 0.f)) t = std::numeric_limits<float>::min();
  const auto within = [&](float limit) {
    std::size_t kept = 0;
    for (std::size_t s = 0; s < count; ++s) {
      kept += detail::distancesAtMost(spans[s].x, spans[s].y, spans[s].z, spans[s].n, px, py, pz,
                                      limit, small.data() + kept);
    }
    return kept;
  };
  std::size_t kept = within(t);
  while (kept < want) {
    const float grow = kept == 0 ? 4.0f : static_cast<float>(want + 4) / static_cast<float>(kept);
    t *= std::min(4.0f, std::max(1.3f, grow));
    kept = within(t);
  }
  // Seven lower thresholds, counted in one pass over the kept candidates, bracket the
  // want-th smallest.
  static constexpr float kLadder[8] = {0.47f, 0.51f, 0.556f, 0.59f, 0.63f, 0.70f, 0.81f, 1.0f};
  float ladder[8];
  for (int j = 0; j < 7; ++j) ladder[j] = t * kLadder[j];
  ladder[7] = t;
  std::size_t counts[8];
  detail::countAtMostMany(small.data(), kept, ladder, counts);
  int j = 0;  // the first rung holding `want` (counts[7] == kept >= want), without branches
  for (int i = 0; i < 7; ++i) j += counts[i] < want;
  if (scratch.size() < 2 * kept + 32) scratch.resize(2 * kept + 32);
  return detail::sumSqrtSmallestBracketed(small.data(), kept, want, j > 0 ? ladder[j - 1] : -1.0f,
                                          ladder[j], scratch.data(), kth);
}

}  // namespace

StatisticalOutlierRemoval::StatisticalOutlierRemoval(int k, double std_mul)
    : k_(k), std_mul_(std_mul) {
  if (k < 1) {
    throw Error("statistical outlier removal: k (number of neighbours) must be >= 1, got " +
                std::to_string(k));
  }
  if (!std::isfinite(std_mul)) {
    std::ostringstream os;
    os << "statistical outlier removal: std multiplier must be finite, got " << std_mul;
    throw Error(os.str());
  }
}


void StatisticalOutlierRemoval::buildGrid(double cell) {
  const std::size_t n = qx_.size();
  cell_ = static_cast<float>(cell);
  nx_ = static_cast<int>(std::floor((hi_[0] - min_x_) / cell)) + 1;
  ny_ = static_cast<int>(std::floor((hi_[1] - min_y_) / cell)) + 1;
  nz_ = static_cast<int>(std::floor((hi_[2] - min_z_) / cell)) + 1;
  const std::size_t total = static_cast<std::size_t>(nx_) * ny_ * nz_;
  point_cell_.resize(n);
  cell_start_.assign(total + 1, 0);
  const float inv = 1.0f / cell_;
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = std::min(nx_ - 1, static_cast<int>((qx_[i] - min_x_) * inv));
    const int iy = std::min(ny_ - 1, static_cast<int>((qy_[i] - min_y_) * inv));
    const int iz = std::min(nz_ - 1, static_cast<int>((qz_[i] - min_z_) * inv));
    const auto c = static_cast<std::uint32_t>((static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix);
    point_cell_[i] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  xs_.resize(n), ys_.resize(n), zs_.resize(n);
  sorted_source_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = fill_[point_cell_[i]]++;
    xs_[s] = qx_[i], ys_[s] = qy_[i], zs_[s] = qz_[i];
    sorted_source_[s] = static_cast<std::uint32_t>(i);
  }
}

void StatisticalOutlierRemoval::gather(int ci, int cj, int ck, int r, Scratch& w) const {
  const int lo[3] = {std::max(ci - r, 0), std::max(cj - r, 0), std::max(ck - r, 0)};
  const int hi[3] = {std::min(ci + r, nx_ - 1), std::min(cj + r, ny_ - 1), std::min(ck + r, nz_ - 1)};
  thread_local std::vector<Span> rows;
  const std::size_t m = boxRows(cell_start_, xs_, ys_, zs_, nx_, ny_, lo, hi, rows);
  w.cx.resize(m), w.cy.resize(m), w.cz.resize(m);
  std::size_t at = 0;
  for (const Span& row : rows) {
    std::copy(row.x, row.x + row.n, w.cx.begin() + at);
    std::copy(row.y, row.y + row.n, w.cy.begin() + at);
    std::copy(row.z, row.z + row.n, w.cz.begin() + at);
    at += row.n;
  }
}

bool StatisticalOutlierRemoval::meanFromBlock(std::size_t q, int ci, int cj, int ck, int r,
                                              Scratch& w) {
  const std::size_t want_all = static_cast<std::size_t>(k_) + 1;  // PCL: k + 1 incl. the query
  const std::size_t m = w.cx.size();
  const bool whole = ci - r <= 0 && cj - r <= 0 && ck - r <= 0 && ci + r >= nx_ - 1 &&
                     cj + r >= ny_ - 1 && ck + r >= nz_ - 1;
  if (m < want_all && !whole) return false;
  const std::size_t want = std::min(want_all, m);
  const float px = qx_[q], py = qy_[q], pz = qz_[q];
  // The first threshold: 1.8x the last query's k-th squared distance (neighbouring queries
  // have similar radii), which keeps at least k + 1 candidates and few more.
  const float t = 1.8f * (w.guess > 0.f ? w.guess : cell_ * cell_);
  float kth = 0.f;
  const Span block{w.cx.data(), w.cy.data(), w.cz.data(), m};
  const double sum = nearestSqrtSum(&block, 1, m, px, py, pz, want, t, w.small, w.d2, &kth);
  w.guess = kth;
  if (!whole) {
    // Points outside the block lie beyond one of its faces inside the grid.
    const float p[3] = {px, py, pz}, origin[3] = {min_x_, min_y_, min_z_};
    const int lo[3] = {ci - r, cj - r, ck - r}, hi[3] = {ci + r, cj + r, ck + r};
    const int n[3] = {nx_, ny_, nz_};
    const float reach = boxReach(p, lo, hi, n, origin, cell_) * (1.0f - 1e-4f);
    if (kth > reach * reach) return false;  // w.guess: the block's bound on the k-th distance
  }
  // PCL sums sqrt of the k + 1 nearest squared distances except the first (the query, 0),
  // in double; with fewer points it sums what exists and still divides by k.
  mean_dist_[q] = static_cast<float>(sum / k_);
  return true;
}

void StatisticalOutlierRemoval::meanGrowing(std::size_t q, int r0, Scratch& w) {
  const std::uint32_t cell = point_cell_[q];
  const int home[3] = {static_cast<int>(cell % nx_), static_cast<int>((cell / nx_) % ny_),
                       static_cast<int>(cell / (static_cast<std::uint32_t>(nx_) * ny_))};
  const int n[3] = {nx_, ny_, nz_};
  const float p[3] = {qx_[q], qy_[q], qz_[q]};
  const float origin[3] = {min_x_, min_y_, min_z_};
  const std::size_t want_all = static_cast<std::size_t>(k_) + 1;
  std::vector<Span>& rows = rowScratch();  // candidates searched in place, without a copy
  // Searches the cells [lo, hi] from the limit t; true, with the mean stored, when no point
  // outside them can be nearer than the k-th distance found. `found` receives that distance
  // when the cells hold k + 1 points (0 otherwise).
  const auto search = [&](const int lo[3], const int hi[3], float t, float* found) {
    *found = 0.f;
    const std::size_t m = boxRows(cell_start_, xs_, ys_, zs_, nx_, ny_, lo, hi, rows);
    const bool whole = lo[0] == 0 && lo[1] == 0 && lo[2] == 0 && hi[0] == nx_ - 1 &&
                       hi[1] == ny_ - 1 && hi[2] == nz_ - 1;
    if (m < want_all && !whole) return false;
    float kth = 0.f;
    const double sum = nearestSqrtSum(rows.data(), rows.size(), m, p[0], p[1], p[2],
                                      std::min(want_all, m), t, w.small, w.d2, &kth);
    *found = kth;
    const float reach = boxReach(p, lo, hi, n, origin, cell_) * (1.0f - 1e-4f);
    if (!whole && kth > reach * reach) return false;
    mean_dist_[q] = static_cast<float>(sum / k_);
    w.guess = kth;
    return true;
  };
  // After a search whose k-th squared distance `bound` was not proven, the k nearest lie
  // within sqrt(bound): the cells meeting the cube of that half-width (plus a margin) around
  // the query hold them, and the search over those, from the limit `bound`, is proven.
  float bound = r0 > kBlockRadius ? w.guess : 0.f;
  for (int r = r0;; r = r * 2) {
    float found = 0.f;
    if (bound > 0.f) {
      const float d = std::sqrt(bound) * (1.0f + 1e-3f);
      const float inv = 1.0f / cell_;
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        const float top = static_cast<float>(n[a] - 1);
        lo[a] = static_cast<int>(std::min(top, std::max(0.f, std::floor((p[a] - d - origin[a]) * inv))));
        hi[a] = static_cast<int>(std::min(top, std::max(0.f, std::floor((p[a] + d - origin[a]) * inv))));
      }
      if (search(lo, hi, bound, &found)) return;
    }
    // Blocks of doubling radius around the query's cell, until one is proven or holds k + 1
    // points (a bound for the next round).
    const int lo[3] = {std::max(home[0] - r, 0), std::max(home[1] - r, 0), std::max(home[2] - r, 0)};
    const int hi[3] = {std::min(home[0] + r, nx_ - 1), std::min(home[1] + r, ny_ - 1),
                       std::min(home[2] + r, nz_ - 1)};
    if (search(lo, hi, 1.8f * (w.guess > 0.f ? w.guess : cell_ * cell_), &found)) return;
    bound = found;
  }
}

void StatisticalOutlierRemoval::blockMeans(std::size_t cell_begin, std::size_t cell_end) {
  Scratch w, wide;
  const std::size_t stride_z = static_cast<std::size_t>(nx_) * ny_;
  const std::size_t want = static_cast<std::size_t>(k_) + 1;
  for (std::size_t cell = cell_begin; cell < cell_end; ++cell) {
    const std::uint32_t qb = cell_start_[cell], qe = cell_start_[cell + 1];
    if (qb == qe) continue;
    const int ci = static_cast<int>(cell % nx_);
    const int cj = static_cast<int>((cell / nx_) % ny_);
    const int ck = static_cast<int>(cell / stride_z);
    gather(ci, cj, ck, kBlockRadius, w);  // shared by every query of this cell
    for (std::uint32_t s = qb; s < qe; ++s) {
      const std::uint32_t q = sorted_source_[s];
      if (!meanFromBlock(q, ci, cj, ck, kBlockRadius, w)) {
        // With k + 1 candidates the failed search left its k-th distance, a bound.
        wide.guess = w.cx.size() >= want ? w.guess : 0.f;
        meanGrowing(q, 2 * kBlockRadius, wide);
        w.guess = wide.guess;
      }
    }
  }
}

void StatisticalOutlierRemoval::filter(const Cloud& in, Cloud& out, int threads) {
  if (&in == &out) throw Error("statistical outlier removal: output must not alias input");
  out.clear();
  out.header = in.header;
  out.height = 1;
  out.is_dense = true;
  finite_index_.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto& p = in[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
      finite_index_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::size_t n = finite_index_.size();
  mean_dist_.assign(n, 0.f);
  threshold_ = 0.0;
  if (n == 0) {
    out.width = 0;
    return;
  }

  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                 std::numeric_limits<float>::lowest()};
  qx_.resize(n), qy_.resize(n), qz_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = in[finite_index_[i]];
    qx_[i] = p.x, qy_[i] = p.y, qz_[i] = p.z;
    lo[0] = std::min(lo[0], p.x), hi[0] = std::max(hi[0], p.x);
    lo[1] = std::min(lo[1], p.y), hi[1] = std::max(hi[1], p.y);
    lo[2] = std::min(lo[2], p.z), hi[2] = std::max(hi[2], p.z);
  }
  min_x_ = lo[0], min_y_ = lo[1], min_z_ = lo[2];
  hi_[0] = hi[0], hi_[1] = hi[1], hi_[2] = hi[2];
  const double ex = std::max(1e-6, double(hi[0]) - lo[0]);
  const double ey = std::max(1e-6, double(hi[1]) - lo[1]);
  const double ez = std::max(1e-6, double(hi[2]) - lo[2]);
  const double extent = std::max({ex, ey, ez});
  const double max_cells = std::max(64.0, 4.0 * double(n));
  auto bounded = [&](double c) {
    c = std::max(c, extent * 1e-6);
    while ((std::floor(ex / c) + 1) * (std::floor(ey / c) + 1) * (std::floor(ez / c) + 1) > max_cells) {
      c *= 1.25;
    }
    return c;
  };
  // First grid: the point spacing over the cloud's bounding-box surface. The k-NN radius of
  // a few sample points then sets the cell of the block search (about one radius).
  buildGrid(bounded(std::sqrt((ex * ey + ey * ez + ex * ez) / double(n))));
  Scratch w;
  std::vector<float> radii;
  const std::size_t samples = std::min<std::size_t>(n, 32);
  for (std::size_t i = 0; i < samples; ++i) {
    w.guess = 0.f;
    meanGrowing(i * n / samples, 1, w);
    radii.push_back(std::sqrt(w.guess));
  }
  std::nth_element(radii.begin(), radii.begin() + radii.size() * 7 / 8, radii.end());
  const double radius = radii[radii.size() * 7 / 8];
  buildGrid(bounded(radius > 0 ? radius * 1.05 / kBlockRadius : extent));
  const std::size_t cells = cell_start_.size() - 1;
  threads = std::max(1, std::min<int>(threads, static_cast<int>(n / 1024) + 1));
  if (threads == 1) {
    blockMeans(0, cells);
  } else {
    // Split the cells so that each thread gets about the same number of points.
    std::vector<std::thread> pool;
    std::size_t begin = 0;
    for (int t = 1; t <= threads; ++t) {
      const auto target = static_cast<std::uint32_t>(n * t / threads);
      const std::size_t end =
          t == threads ? cells
                       : static_cast<std::size_t>(
                             std::lower_bound(cell_start_.begin(), cell_start_.end(), target) -
                             cell_start_.begin());
      if (t == threads) {
        blockMeans(begin, end);  // the last share on the calling thread
      } else {
        pool.emplace_back([this, begin, end] { blockMeans(begin, end); });
      }
      begin = std::max(begin, end);
    }
    for (auto& th : pool) th.join();
  }

  // Mean and standard deviation exactly as pcl::StatisticalOutlierRemoval computes them.
  double sum = 0, sq_sum = 0;
  for (const float d : mean_dist_) {
    sum += d;
    sq_sum += d * d;  // float product, as PCL
  }
  const double valid = static_cast<double>(n);
  const double mean = sum / valid;
  const double variance = (sq_sum - sum * sum / valid) / (valid - 1);
  const double stddev = std::sqrt(variance);
  threshold_ = mean + std_mul_ * stddev;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (mean_dist_[i] > threshold_) continue;  // a NaN threshold (one point) keeps it, as PCL
    out.push_back(in[finite_index_[i]]);
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
}

}  // namespace drqn::pointcloud
