/// @file camera.hpp  Raycast depth camera (Kinect v1 by default) over a World, with the
/// Kinect noise model; images as 16-bit millimetres and clouds in the camera and robot
/// frames. The intrinsics and mount come from pointcloud::DepthCamera.
#pragma once

#include "drqn/pointcloud/camera.hpp"
#include "drqn/pointcloud/types.hpp"
#include "drqn/sim/types.hpp"
#include "drqn/sim/world.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::sim {

/// Noise model of the simulated Kinect. With enabled = false the camera returns the exact
/// z-depth (then only the valid range applies).
///
/// Per pixel, in this order: lateral jitter of the ray (normal, sigma lateral_px at 640 px
/// width, scaled to the resolution); dropout with probability dropout_prob, or always when
/// the ray meets the surface at |cos(incidence)| < grazing_cos; axial noise and disparity
/// quantisation that together have the standard deviation
/// sigma_z = axial_a + axial_b * (z - axial_z0)^2 (Nguyen, Izadi, Lovell 2012): a normal
/// deviate of sigma sqrt(sigma_z^2 - q^2/12) is added, then z is rounded to the Kinect's
/// disparity grid of step q = z^2 / (baseline * focal) / subpixel; the valid range test on
/// the measured z; finally, with probability speckle_prob, a valid or invalid pixel becomes
/// an outlier with depth uniform in the valid range.
struct NoiseConfig {
  bool enabled = true;
  double axial_a_m = 0.0012;
  double axial_b_per_m = 0.0019;
  double axial_z0_m = 0.4;
  double lateral_px = 0.8;        ///< at 640 px width
  bool quantize = true;
  double baseline_m = 0.075;
  double focal_px = 580.0;        ///< at 640 px width
  double subpixel = 8.0;          ///< disparity steps per pixel
  double dropout_prob = 0.01;
  double grazing_cos = 0.08;
  double speckle_prob = 0.002;

  /// Axial standard deviation of the formula at depth z (metres).
  double axialSigma(double z_m) const;
  /// Disparity quantisation step at depth z (metres), 0 when quantize is off.
  double quantStep(double z_m) const;
  /// Throws Error naming the first field out of its domain.
  void validate() const;
  /// Reads the keys named like the fields without their unit suffix (axial_a, lateral_px,
  /// ...); unknown keys throw Error.
  static NoiseConfig fromYaml(const YAML::Node& node);
};

/// One ray per pixel into a World, from the camera mounted on the robot. Pixel (u, v) casts
/// along optical direction ((u - cx)/fx, (v - cy)/fy, 1). Depth is the z-coordinate in the
/// optical frame. Obstacles are culled per frame by their projected bounding rectangle, so
/// the cost grows with the image area they cover, not with their number.
class RaycastCamera {
 public:
  /// Throws Error (from the camera's or noise model's validation) on bad parameters.
  explicit RaycastCamera(const pointcloud::DepthCamera& camera = {},
                         const NoiseConfig& noise = {});

  const pointcloud::DepthCamera& camera() const { return camera_; }
  const NoiseConfig& noise() const { return noise_; }
  /// Pose of the optical frame in the world for a robot pose.
  Eigen::Isometry3d cameraToWorld(const Pose2D& robot) const;

  /// Renders a depth image (row-major width*height, metres, 0 = invalid) with noise drawn
  /// from `rng` (untouched when noise is disabled).
  void render(const World& world, const Pose2D& robot, Rng& rng, std::vector<float>& depth_m);
  /// The noise-free image by Bullet's rayTest, one ray per pixel (the reference).
  void renderBullet(const World& world, const Pose2D& robot, std::vector<float>& depth_m) const;

  /// Metres to the on-disk convention: millimetres, rounded, 0 = invalid.
  static void toMillimetres(const std::vector<float>& depth_m, std::vector<std::uint16_t>& mm);

 private:
  pointcloud::DepthCamera camera_;
  NoiseConfig noise_;
  std::vector<Eigen::Vector3d> rays_cam_;  // per pixel, z = 1
  std::vector<double> best_t_;
  std::vector<float> best_cos_;
  std::vector<Eigen::Vector3d> rays_world_;
};

/// Writes a 16-bit single-channel PNG of millimetres (width*height values, row-major)
/// atomically. Throws Error naming the path on failure or size mismatch.
void writeDepthPng(const std::string& path, const std::vector<std::uint16_t>& depth_mm,
                   int width, int height);

}  // namespace drqn::sim
