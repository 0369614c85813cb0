/// @file voxel_grid.hpp  Voxel-grid down-sampling with the semantics of pcl::VoxelGrid.
#pragma once

#include "drqn/pointcloud/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace drqn::pointcloud {

/// One point per occupied cubic voxel, at the centroid of the voxel's points, in the order of
/// pcl::VoxelGrid (voxels sorted by their linear index x + nx*(y + ny*z) over the cloud's
/// bounding box). Non-finite points are skipped. Unlike pcl::VoxelGrid, which returns the
/// input unchanged when the grid has more than 2^31 cells, voxel indices are 64-bit: a cloud
/// spanning kilometres gives the right answer; a grid beyond 2^62 cells throws Error.
/// The object keeps its buffers between calls: no allocation in steady state.
class VoxelGrid {
 public:
  /// Throws Error unless leaf_m is finite and positive.
  explicit VoxelGrid(float leaf_m = 0.05f);

  float leaf() const { return leaf_m_; }
  /// Filters `in` into `out` (unorganized, is_dense). `out` must not alias `in`.
  void filter(const Cloud& in, Cloud& out);
  /// Throws the Error filter() would for `in` (voxel indices or a grid out of range), without
  /// filtering: the same refusal for PCL's VoxelGrid, which would return the input unfiltered.
  void check(const Cloud& in) const;

 private:
  struct Grid {
    std::size_t finite = 0;     // points with three finite coordinates
    std::int64_t min_b[3]{};    // smallest voxel index per axis
    std::int64_t div[3]{};      // voxels per axis
  };
  Grid grid(const Cloud& in) const;

  float leaf_m_;
  float inverse_leaf_;
  std::vector<std::uint64_t> keys_, sorted_keys_, keys_tmp_;
  std::vector<std::uint32_t> order_, order_tmp_;
  std::vector<std::uint32_t> slot_of_cell_;     // dense path: voxel index -> accumulator slot
  std::vector<std::array<double, 4>> sums_;     // dense path: x, y, z sums and count per slot
};

}  // namespace drqn::pointcloud
