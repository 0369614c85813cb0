/// @file perception.hpp  The sensing chain of one robot, shared by the simulator's Env and
/// drqn::Navigator on a real robot: a cloud in the camera's optical frame -> robot frame ->
/// the filter pipeline -> the rolling costmap -> the last frame_stack costmap images, and the
/// observation the policies read. Depends on pointcloud and costmap only (no simulator).
#pragma once

#include "drqn/core/math.hpp"
#include "drqn/core/pose.hpp"
#include "drqn/costmap/costmap.hpp"
#include "drqn/perception/error.hpp"
#include "drqn/perception/robot.hpp"
#include "drqn/pointcloud/camera.hpp"
#include "drqn/pointcloud/pipeline.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace drqn::perception {

/// The robot's camera: pointcloud::DepthCamera's 80 x 60 Kinect v1-like view (57 x 43
/// degrees, 0.8-4.0 m) 0.60 m above the floor, pitched 5 degrees down (docs/design.md,
/// "Sensing": the shelf slabs and table tops a 15-degree pitch never sees from near).
inline pointcloud::DepthCamera defaultCamera() {
  pointcloud::DepthCamera c;
  c.mount.pitch_rad = 5.0 * core::kPi / 180.0;
  return c;
}
/// The robot's filter pipeline: the paper's, with the outlier filter's radius rescue keeping
/// voxels that 2 voxels within 0.075 m support (thin rows: a table top's edge).
inline pointcloud::PipelineConfig defaultPipeline() {
  pointcloud::PipelineConfig p;
  p.rescue_neighbors = 2;
  return p;
}

/// What the sensing chain and the policies need to know of the robot: its body and control
/// period, its camera, the filters, the costmap and the frames per observation. The
/// simulator's sim::EnvConfig extends it; drqn::NavigatorConfig is built from it.
struct SensingConfig {
  RobotConfig robot;
  pointcloud::DepthCamera camera = defaultCamera();         ///< 80 x 60, 57 x 43 degrees, 0.8-4.0 m, 0.60 m / 5 degrees
  pointcloud::PipelineConfig pipeline = defaultPipeline();  ///< in the simulator threads must be 1 (determinism)
  costmap::CostmapConfig costmap;
  int frame_stack = 3;  ///< costmaps per observation
};

/// The observation of one step, a plain struct.
struct Observation {
  /// frame_stack x rows x cols uint8 costmap images (docs/design.md encoding), frame-major,
  /// oldest first, each row-major.
  std::vector<std::uint8_t> maps;
  /// [goal distance (m), goal bearing (rad, atan2 in the robot frame, left positive),
  ///  linear velocity (m/s), angular velocity (rad/s)].
  std::array<float, 4> state{};
};

/// The state part of an observation: [goal distance, goal bearing in the robot frame, v, ω]
/// for a robot at `pose` with a goal at (goal_x_m, goal_y_m) and velocity `velocity`.
std::array<float, 4> observationState(const core::Pose2D& pose, double goal_x_m, double goal_y_m,
                                      const Velocity& velocity);

/// Wall time of the stages of Perception::update, milliseconds.
struct PerceptionTiming {
  double filter_ms = 0.0;   ///< camera -> robot frame and the filter pipeline
  double costmap_ms = 0.0;  ///< costmap update and the history push
};

/// The sensing chain of one robot. Not thread-safe; movable.
class Perception {
 public:
  /// Throws (pointcloud or costmap Error) for an invalid camera, pipeline or costmap, Error
  /// for frame_stack < 1.
  Perception(const pointcloud::DepthCamera& camera, const pointcloud::PipelineConfig& pipeline,
             const costmap::CostmapConfig& costmap, int frame_stack);
  /// The chain of a sensing configuration.
  explicit Perception(const SensingConfig& sensing)
      : Perception(sensing.camera, sensing.pipeline, sensing.costmap, sensing.frame_stack) {}

  /// Forgets the costmap memory and the image history.
  void reset();
  /// Forgets the image history only: the next update() fills every slot with its image.
  void restartHistory();
  /// One reading: `cloud_camera` in the optical frame (NaN points allowed, empty valid), taken
  /// at odometry pose `pose` and time `stamp_s` (non-decreasing). Throws costmap::Error, with
  /// the costmap and history unchanged, on a non-finite pose or stamp or a decreasing stamp.
  void update(const pointcloud::Cloud& cloud_camera, const core::Pose2D& pose, double stamp_s);
  /// True once update() has run since construction, reset() or restartHistory().
  bool hasFrames() const { return frame_head_ >= 0; }
  /// The history (oldest first, missing older frames repeat the first one) and the state of
  /// observationState(); maps are empty before the first update().
  Observation observation(const core::Pose2D& pose, double goal_x_m, double goal_y_m,
                          const Velocity& velocity) const;

  const pointcloud::DepthCamera& camera() const { return camera_; }
  int frameStack() const { return static_cast<int>(frames_.size()); }
  const costmap::LocalCostmap& costmap() const { return costmap_; }
  /// The last reading in the robot frame (organized like the input) and after the filters.
  const pointcloud::Cloud& robotCloud() const { return cloud_robot_; }
  const pointcloud::Cloud& filteredCloud() const { return filtered_; }
  const PerceptionTiming& lastTiming() const { return timing_; }

 private:
  pointcloud::DepthCamera camera_;
  pointcloud::Pipeline pipeline_;
  costmap::LocalCostmap costmap_;
  std::vector<std::vector<std::uint8_t>> frames_;  // ring of the last frame_stack images
  int frame_head_ = -1;
  pointcloud::Cloud cloud_robot_, filtered_;
  PerceptionTiming timing_;
};

}  // namespace drqn::perception
