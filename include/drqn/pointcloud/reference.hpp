/// @file reference.hpp  PCL's own filters behind the module's interface: the reference the
/// project's filters are tested and benchmarked against (`--reference-pcl`).
#pragma once

#include "drqn/pointcloud/types.hpp"

#include <vector>

namespace drqn::pointcloud::reference {

/// pcl::VoxelGrid with the given leaf (all fields down-sampled, as PCL's default).
void voxelGrid(const Cloud& in, float leaf_m, Cloud& out);
/// pcl::StatisticalOutlierRemoval with mean_k = k and the given sigma multiplier.
void statisticalOutlierRemoval(const Cloud& in, int k, double std_mul, Cloud& out);
/// The same filter as a mask: keep[i] = 1 for its inliers, 0 for the rest (resized to in).
void statisticalOutlierRemovalKeep(const Cloud& in, int k, double std_mul, std::vector<char>& keep);
/// pcl::RadiusOutlierRemoval (radius, min_neighbors): sets keep[i] = 1 for its inliers and
/// leaves the other entries as they are (keep must have in's size).
void radiusOutlierRemovalKeep(const Cloud& in, float radius_m, int min_neighbors, std::vector<char>& keep);

}  // namespace drqn::pointcloud::reference
