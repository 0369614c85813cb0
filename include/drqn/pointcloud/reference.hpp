/// @file reference.hpp  PCL's own filters behind the module's interface: the reference the
/// project's filters are tested and benchmarked against (`--reference-pcl`).
#pragma once

#include "drqn/pointcloud/types.hpp"

namespace drqn::pointcloud::reference {

/// pcl::VoxelGrid with the given leaf (all fields down-sampled, as PCL's default).
void voxelGrid(const Cloud& in, float leaf_m, Cloud& out);
/// pcl::StatisticalOutlierRemoval with mean_k = k and the given sigma multiplier.
void statisticalOutlierRemoval(const Cloud& in, int k, double std_mul, Cloud& out);

}  // namespace drqn::pointcloud::reference
