/// @file radius_count.hpp  Neighbour counts within a radius on a hashed grid: the inlier rule
/// of pcl::RadiusOutlierRemoval (at least min_neighbors other points within the radius).
#pragma once

#include "drqn/pointcloud/types.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace drqn::pointcloud {

/// Counts, for a point of an indexed cloud, the other points nearer than the radius (strictly,
/// as PCL's kd-tree radius search).
/// The grid's cell is the radius, so a query reads the 27 cells around its own. Buffers are
/// reused across build() calls.
class RadiusCounter {
 public:
  /// Indexes the points of `cloud`, which must all be finite and must outlive the queries.
  /// Throws Error unless radius_m is finite and positive.
  void build(const Cloud& cloud, float radius_m);
  /// Other points within the radius of point `i` of the indexed cloud, counted up to `cap`.
  int count(std::size_t i, int cap) const;

 private:
  std::uint64_t key(int cx, int cy, int cz) const;
  const Cloud* cloud_ = nullptr;
  float radius_ = 0.f;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cells_;  // (cell key, point), sorted
  std::vector<std::int32_t> cell_xyz_;                          // point -> cell x, y, z
};

/// The inlier rule of pcl::RadiusOutlierRemoval on a cloud of finite points: marks
/// keep[i] = 1 where point i has at least `min_neighbors` other points within radius_m. Only
/// the points with keep[i] == 0 on entry are tested (points already kept stay kept). Returns
/// the number of points it marked.
std::size_t radiusRescue(const Cloud& cloud, float radius_m, int min_neighbors, RadiusCounter& counter,
                  std::vector<char>& keep);

}  // namespace drqn::pointcloud
