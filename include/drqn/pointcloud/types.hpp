/// @file types.hpp  Point and cloud types of the pointcloud module, and its error type.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>

namespace drqn::pointcloud {

/// A 3D point in metres; x, y, z only (PCL's PointXYZ, 16 bytes with padding).
using Point = pcl::PointXYZ;
/// A cloud of points. Organized clouds (height > 1) may contain NaN points.
using Cloud = pcl::PointCloud<Point>;

/// Thrown for bad input or bad configuration; the message names the offending value or file.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace drqn::pointcloud
