#include "drqn/pointcloud/reference.hpp"

#include <pcl/filters/radius_outlier_removal.h>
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

void statisticalOutlierRemovalKeep(const Cloud& in, int k, double std_mul, std::vector<char>& keep) {
  pcl::StatisticalOutlierRemoval<Point> filter;
  filter.setMeanK(k);
  filter.setStddevMulThresh(std_mul);
  keep.assign(in.size(), 0);
  if (in.empty()) return;
  filter.setInputCloud(borrow(in));
  pcl::Indices kept;
  filter.filter(kept);
  for (const auto i : kept) keep[static_cast<std::size_t>(i)] = 1;
}

void radiusOutlierRemovalKeep(const Cloud& in, float radius_m, int min_neighbors, std::vector<char>& keep) {
  if (keep.size() != in.size()) throw Error("radius outlier removal: keep mask size differs from the cloud's");
  if (in.empty()) return;  // PCL's kd-tree refuses an empty cloud
  pcl::RadiusOutlierRemoval<Point> filter;
  filter.setRadiusSearch(radius_m);
  filter.setMinNeighborsInRadius(min_neighbors);
  filter.setInputCloud(borrow(in));
  pcl::Indices kept;
  filter.filter(kept);
  for (const auto i : kept) keep[static_cast<std::size_t>(i)] = 1;
}

}  // namespace drqn::pointcloud::reference
