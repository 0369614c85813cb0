/// @file costmap.hpp  LocalCostmap: the rolling, egocentric local costmap with memory,
/// raytrace clearing and the robot footprint (DESIGN.md, "Costmap").
#pragma once

#include "drqn/costmap/frame_stack.hpp"
#include "drqn/costmap/render.hpp"
#include "drqn/costmap/types.hpp"
#include "drqn/pointcloud/camera.hpp"
#include "drqn/pointcloud/types.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>

namespace drqn::costmap {

/// A rolling local costmap, robot-centred and heading-aligned, exported as the uint8 image of
/// DESIGN.md.
///
/// Image layout: rows() x cols() uint8, row-major. Cell (row r, column c) covers robot-frame
/// x in [h - res(r+1), h - res r), y in [h - res(c+1), h - res c), h = size/2: row 0 is h
/// ahead, column 0 is h to the left, the robot's centre is the corner shared by rows and
/// columns n/2-1 and n/2. Coordinates are binned with floor (not truncation toward zero).
///
/// Memory: cells are kept in a world-aligned grid (the frame of the first pose after
/// construction or reset(), at resolution/memory_subdivision) that scrolls by whole cells;
/// the image is resampled from it at every update, so rotations neither smear nor drift.
/// Memory cells that leave the window are forgotten (UNKNOWN when they come back).
///
/// update() order: roll to the pose, clear (raytrace), mark (floor FREE, obstacles), and the
/// footprint is drawn on the exported image. See docs/costmap.md for the clearing rules.
///
/// Not thread-safe; copies are deep; a moved-from map may only be assigned to or destroyed.
class LocalCostmap {
 public:
  /// Validates the configuration (throws Error). The map starts all UNKNOWN (plus footprint).
  explicit LocalCostmap(const CostmapConfig& config = {});
  ~LocalCostmap();
  LocalCostmap(const LocalCostmap& other);
  LocalCostmap& operator=(const LocalCostmap& other);
  LocalCostmap(LocalCostmap&& other) noexcept;
  LocalCostmap& operator=(LocalCostmap&& other) noexcept;

  const CostmapConfig& config() const;

  /// Forgets everything: all cells UNKNOWN (the footprint still drawn), pose and stamp
  /// forgotten; the next update() anchors the memory grid at its pose.
  void reset();

  /// One sensor reading. `cloud`: filtered points in the robot frame (x forward, y left, z up,
  /// metres; non-finite points are skipped; empty is valid and only rolls). `odom_pose`: the
  /// robot's pose when the cloud was taken. `camera`: intrinsics, valid range and mount, used
  /// for clearing (rays from the camera's optical centre). `stamp_s`: time of the reading,
  /// used only by decay; it must not decrease between updates.
  /// Throws Error (and leaves the map unchanged) on a non-finite pose or stamp, a decreasing
  /// stamp, or an invalid camera.
  void update(const pointcloud::Cloud& cloud, const Pose2D& odom_pose,
              const pointcloud::DepthCamera& camera, double stamp_s = 0.0);

  int rows() const;  ///< cells along x (size_m / resolution_m)
  int cols() const;  ///< cells along y (size_m / resolution_m)
  /// rows()*cols() uint8 values, row-major, DESIGN.md encoding and orientation. Valid until
  /// the next non-const call.
  const std::uint8_t* data() const;
  /// Value of one cell; throws Error if (row, col) is outside the image.
  std::uint8_t at(int row, int col) const;
  /// A deep copy of the image, CV_8UC1, rows() x cols().
  cv::Mat image() const;
  /// Writes rows()*cols() floats, row-major, value/255 (FREE 0, FOOTPRINT 64/255, UNKNOWN
  /// 128/255, OBSTACLE 1): the network input. `out` must hold rows()*cols() floats.
  void toTensor(float* out) const;

  /// True once an update() has set the pose (false after construction and reset()).
  bool hasPose() const;
  /// The pose of the last update (zero before the first).
  Pose2D pose() const;
  /// The image cell containing the robot-frame point (x_m, y_m); false if outside the window.
  bool cellOf(double x_m, double y_m, int& row, int& col) const;

  /// The world-aligned memory behind the image (docs/costmap.md, "Memory"): size x size cells
  /// of resolution_m (config resolution / memory_subdivision) holding FREE, UNKNOWN or
  /// OBSTACLE; cell (i, j), index i*size + j, covers anchor-frame x in
  /// [(origin_i + i) res, (origin_i + i + 1) res) and y in [(origin_j + j) res, ...). Cells
  /// outside the window are UNKNOWN. `cells` is valid until the next non-const call.
  struct Memory {
    const std::uint8_t* cells = nullptr;
    int size = 0;
    double resolution_m = 0.0;
    long origin_i = 0, origin_j = 0;
    Pose2D anchor;  ///< odometry pose of the grid's frame: the first pose after reset()
  };
  Memory memory() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drqn::costmap
