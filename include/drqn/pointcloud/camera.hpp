/// @file camera.hpp  The depth camera model (Kinect v1 by default): intrinsics, valid range,
/// mount on the robot, and depth-image <-> cloud conversion.
#pragma once

#include "drqn/pointcloud/types.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::pointcloud {

/// Pose of the camera's optical frame (z forward, x right, y down) on the robot (x forward,
/// y left, z up, origin on the ground under the robot's centre). Angles in radians; a
/// positive pitch tilts the camera down (ROS convention, rotation about the robot's y axis).
struct CameraMount {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.60;
  double roll_rad = 0.0;
  double pitch_rad = 15.0 * 3.14159265358979323846 / 180.0;
  double yaw_rad = 0.0;

  /// Transform taking points in the optical frame to the robot frame.
  Eigen::Isometry3d cameraToRobot() const;
  /// Reads keys x, y, z (m) and roll, pitch, yaw (degrees); absent keys keep their defaults.
  /// Throws Error naming an unknown key or a non-finite value.
  static CameraMount fromYaml(const YAML::Node& node);
  /// The same, absent keys keeping the values of `start`.
  static CameraMount fromYaml(const YAML::Node& node, const CameraMount& start);
  /// From six values x, y, z (m), roll, pitch, yaw (degrees), the command lines' `--mount`.
  /// Throws Error naming the count or the non-finite value.
  static CameraMount fromValues(const std::vector<double>& values);
  /// Throws Error naming the field unless the mount is one a robot could carry: z in (0, 3] m
  /// (above the floor), x and y within 2 m, pitch within ±90°, roll and yaw within ±180°.
  void validate() const;
};

/// Pinhole depth camera with a valid range. Pixel (u, v), u to the right and v down, has its
/// ray through optical-frame direction ((u - cx)/fx, (v - cy)/fy, 1). Depth is z along the
/// optical axis, not ray length.
struct DepthCamera {
  int width = 80;
  int height = 60;
  double hfov_rad = 57.0 * 3.14159265358979323846 / 180.0;
  double vfov_rad = 43.0 * 3.14159265358979323846 / 180.0;
  double min_range_m = 0.8;
  double max_range_m = 4.0;
  CameraMount mount;

  double fx() const;  ///< (width/2) / tan(hfov/2), pixels
  double fy() const;  ///< (height/2) / tan(vfov/2), pixels
  double cx() const;  ///< (width - 1)/2: the image centre lies between pixels for even widths
  double cy() const;  ///< (height - 1)/2
  /// Throws Error if a size, angle or range is out of its domain.
  void validate() const;
  /// Reads keys width, height, hfov_deg, vfov_deg, min_range, max_range and a mount map.
  static DepthCamera fromYaml(const YAML::Node& node);
  /// The same, absent keys keeping the values of `start`.
  static DepthCamera fromYaml(const YAML::Node& node, const DepthCamera& start);
};

/// Converts a depth image (row-major, width*height values, millimetres, 0 = invalid, the
/// Kinect/ROS convention) to an organized cloud in the optical frame. Depths outside the
/// camera's valid range become NaN points. Throws Error if the size does not match.
void depthToCloud(const std::vector<std::uint16_t>& depth_mm, const DepthCamera& camera,
                  Cloud& out);

/// Applies a rigid transform to every point; NaN points stay NaN. `out` may alias `in`.
void transformCloud(const Cloud& in, const Eigen::Isometry3d& transform, Cloud& out);

}  // namespace drqn::pointcloud
