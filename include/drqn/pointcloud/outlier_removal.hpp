/// @file outlier_removal.hpp  Statistical outlier removal with the semantics of
/// pcl::StatisticalOutlierRemoval, on a uniform-grid exact k-nearest-neighbour search.
#pragma once

#include "drqn/pointcloud/types.hpp"

#include <cstdint>
#include <vector>

namespace drqn::pointcloud {

/// For each point, the mean Euclidean distance to its k nearest neighbours (itself
/// excluded); keeps the points whose mean is at most mu + std_mul * sigma over the cloud.
/// Matches pcl::StatisticalOutlierRemoval exactly, including its corner cases: with fewer
/// than k other points, the sum over the available neighbours is still divided by k; a
/// single point is kept. Non-finite points are removed. The neighbour search is exact.
class StatisticalOutlierRemoval {
 public:
  /// Throws Error unless k >= 1 and std_mul is finite.
  StatisticalOutlierRemoval(int k = 50, double std_mul = 1.0);

  int k() const { return k_; }
  double stdMul() const { return std_mul_; }

  /// Filters `in` into `out` (unorganized, is_dense, input order kept). `out` must not alias
  /// `in`. Uses up to `threads` threads for the neighbour search (1 = the calling thread).
  void filter(const Cloud& in, Cloud& out, int threads = 1);

  /// Mean k-NN distance of each finite input point of the last filter() call, in order.
  const std::vector<float>& meanDistances() const { return mean_dist_; }
  /// The keep threshold mu + std_mul * sigma of the last call.
  double threshold() const { return threshold_; }

 private:
  struct Scratch {
    std::vector<float> cx, cy, cz, d2, small;
    float guess = 0.f;  // squared-distance threshold carried from the last query
  };
  static constexpr int kBlockRadius = 1;  // cells around a query's cell searched first
  void buildGrid(double cell_m);
  void gather(int ci, int cj, int ck, int r, Scratch& w) const;
  bool meanFromBlock(std::size_t q, int ci, int cj, int ck, int r, Scratch& w);
  void meanGrowing(std::size_t q, int r0, Scratch& w);
  void blockMeans(std::size_t cell_begin, std::size_t cell_end);

  int k_;
  double std_mul_;
  double threshold_ = 0.0;
  std::vector<std::uint32_t> finite_index_;   // finite-point index -> input index
  std::vector<float> qx_, qy_, qz_;            // finite points, input order
  std::vector<float> xs_, ys_, zs_;            // finite points, sorted by grid cell
  std::vector<std::uint32_t> sorted_source_;  // sorted position -> finite-point index
  std::vector<std::uint32_t> point_cell_;      // finite-point index -> dense cell index
  std::vector<std::uint32_t> cell_start_;      // dense cell index -> first sorted position
  std::vector<std::uint32_t> fill_;            // scratch for the counting sort
  std::vector<float> mean_dist_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  float cell_ = 0.f, min_x_ = 0.f, min_y_ = 0.f, min_z_ = 0.f;
  float hi_[3] = {0.f, 0.f, 0.f};
};

}  // namespace drqn::pointcloud
