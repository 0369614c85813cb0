#include "drqn/pointcloud/reference.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>

namespace drqn::pointcloud::reference {
namespace {
// PCL filters take shared pointers; this one borrows `cloud` for the duration of the call.
Cloud::ConstPtr borrow(const Cloud& cloud) {
  return Cloud::ConstPtr(&cloud, [](const Cloud*) {});
}
}  // namespace

void voxelGrid(const Cloud& in, float leaf_m, Cloud& out) {
  pcl::VoxelGrid<Point> filter;
  filter.setLeafSize(leaf_m, leaf_m, leaf_m);
  filter.setInputCloud(borrow(in));
  filter.filter(out);
}

void statisticalOutlierRemoval(const Cloud& in, int k, double std_mul, Cloud& out) {
  pcl::StatisticalOutlierRemoval<Point> filter;
  filter.setMeanK(k);
  filter.setStddevMulThresh(std_mul);
  filter.setInputCloud(borrow(in));
  filter.filter(out);
}

}  // namespace drqn::pointcloud::reference
