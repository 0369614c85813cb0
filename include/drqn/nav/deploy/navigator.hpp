/// @file navigator.hpp  drqn::Navigator, the deployment API: a trained DRQN driving a real (or
/// simulated) robot from its depth camera and odometry. One update() per depth frame turns a
/// camera-frame cloud, the odometry and the goal into a velocity command and diagnostics.
#pragma once

#include "drqn/costmap/types.hpp"
#include "drqn/nav/control/controller.hpp"
#include "drqn/pointcloud/camera.hpp"
#include "drqn/pointcloud/pipeline.hpp"

#include <opencv2/core.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn {

namespace sim {
struct EnvConfig;
}
namespace costmap {
class LocalCostmap;
}

/// Thrown by the Navigator's constructor and the configuration readers: a bad YAML key or
/// value (named, with its line), a model file that cannot be read or does not fit the
/// configuration (named, with the mismatch).
class NavigatorError : public std::runtime_error {
 public:
  explicit NavigatorError(const std::string& what) : std::runtime_error(what) {}
};

/// Pinhole intrinsics of the depth camera, pixels. Pixel (u, v), u to the right and v down,
/// has its ray through optical-frame direction ((u − cx)/fx, (v − cy)/fy, 1).
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  /// Intrinsics of an image of width x height pixels whose edges span the given field of view,
  /// the principal point at the centre: fx = (width/2)/tan(hfov/2), cx = (width − 1)/2 (the
  /// convention of pointcloud::DepthCamera).
  static CameraIntrinsics fromFov(int width, int height, double hfov_rad, double vfov_rad);
  /// The Kinect v1 (57° x 43°) at this resolution.
  static CameraIntrinsics kinectV1(int width = 640, int height = 480);
};

/// Everything the Navigator needs besides the model. Defaults: a Kinect v1 at 640 x 480
/// (57° x 43°, 0.8–4.0 m) mounted 0.60 m above the ground and pitched down 5°, a robot of
/// radius 0.25 m and height 1.35 m, the paper's filters with the outlier filter's radius
/// rescue and the 6 m x 6 m costmap (docs/design.md, "Sensing defaults").
///
/// YAML (every key optional; unknown keys throw NavigatorError naming them):
///   camera:   {width, height, fx, fy, cx, cy | hfov_deg, vfov_deg, min_range, max_range,
///              mount: {x, y, z (m), roll, pitch, yaw (degrees)}}
///   robot:    {radius, height}           # sets costmap.robot_radius and pipeline.max_height
///   pipeline: {leaf, sor_k, sor_std, max_height, reference_pcl, threads, rescue_neighbors, rescue_radius}  # PipelineConfig::fromYaml
///   costmap:  {size, resolution, floor_height, max_height, robot_radius, ...}  # CostmapConfig::fromYaml
///   frame_stack: 3                       # costmap images per observation
///   period: 0.2                          # control period the model was trained with, s
///   goal_tolerance: 0.3                  # m
///   turn_in_place_deg: 90                # a new goal farther off the heading: turn in place first
///   velocity_source: odometry            # or `command`: which (v, ω) the model sees
///   controller: model                    # or none, hybrid, FILE.yaml, or a map:
///               {planner: {...}, tracker: {...}, recovery: {...}, scan: {...}, shield: {...}}
///                                        # docs/controller.md; the scan turns after reset()
///   limits:   {stale_odometry: 0.5, stale_cloud: 0.5, max_frame_gap: 1.0,
///              max_pose_jump: 0.3, max_yaw_jump_deg: 30}
/// fx/fy (with optional cx/cy, default the image centre) and hfov_deg/vfov_deg are
/// alternatives. A robot.radius or .height that contradicts costmap.robot_radius or
/// pipeline.max_height is an error.
struct NavigatorConfig {
  CameraIntrinsics intrinsics = CameraIntrinsics::kinectV1(640, 480);
  double min_range_m = 0.8;           ///< valid depth range; depth images outside become NaN
  double max_range_m = 4.0;
  pointcloud::CameraMount mount = perception::defaultCamera().mount;  ///< camera optical frame on the robot
  double robot_radius_m = 0.25;
  double robot_height_m = 1.35;
  pointcloud::PipelineConfig pipeline = perception::defaultPipeline();
  costmap::CostmapConfig costmap;
  int frame_stack = 3;
  double period_s = 0.2;
  double goal_tolerance_m = 0.3;
  /// After reset() (a new goal), while the goal's bearing exceeds this, the Navigator turns in
  /// place toward it (v = 0, |ω| = 0.9 rad/s) instead of the policy's command: the model was
  /// trained with the goal within ±60° of the start heading and cannot see behind. Once the
  /// bearing has come within it, the policy drives until the next reset(). ≥ π disables.
  double turn_in_place_rad = 3.14159265358979323846 / 2;
  enum class VelocitySource { Odometry, Command };
  /// Odometry: the state's (v, ω) is the odometry's measured velocity; Command: the last
  /// command the Navigator returned (what the simulator's robot executes exactly).
  VelocitySource velocity_source = VelocitySource::Odometry;
  /// |stamp − odom.stamp| limits: odometry older than the cloud by more than stale_odometry_s
  /// gives StaleOdometry, a cloud older than the odometry by more than stale_cloud_s gives
  /// StaleCloud.
  double stale_odometry_s = 0.5;
  double stale_cloud_s = 0.5;
  /// A gap between consecutive frames longer than this restarts the frame history and the
  /// LSTM state (the costmap memory is kept), s.
  /// A stamp earlier than the previous frame's by more than this is a clock set back: that
  /// frame is ignored (TimeWentBackwards) and the Navigator starts over, as after reset().
  double max_frame_gap_s = 1.0;
  /// Odometry moving farther than the robot's top speeds (0.6 m/s, 0.9 rad/s) allow since
  /// the previous frame, plus these margins, is a PoseJump.
  double max_pose_jump_m = 0.3;
  double max_yaw_jump_rad = 30.0 * 3.14159265358979323846 / 180.0;
  /// [controller] What sits between the model and the wheels (docs/controller.md): `model`
  /// (what the model's metadata records: the controller it was trained in, or none), a preset
  /// (`none`, `hybrid`), a controller file's path, or a map of the schema's sections
  /// (planner, tracker, recovery, scan, shield). controller_from_model: `model`.
  bool controller_from_model = true;
  nav::ControllerConfig controller;

  /// The depth camera model of the costmap's clearing: size, a field of view enclosing every
  /// pixel's ray, valid range, mount.
  pointcloud::DepthCamera camera() const;
  /// Throws NavigatorError naming the first field out of its domain or inconsistent.
  void validate() const;
  /// Reads the YAML above; validates.
  static NavigatorConfig fromYaml(const YAML::Node& node);
  /// Reads a YAML file; errors name the path.
  static NavigatorConfig load(const std::string& path);
  /// The configuration that sees what `sensing` describes (its camera, filters, costmap,
  /// robot, frame stack and period; a simulated environment's sim::EnvConfig is one) and
  /// stops within `goal_tolerance_m` of the goal (the simulator's reward.goal_tolerance).
  static NavigatorConfig fromSensing(const perception::SensingConfig& sensing, double goal_tolerance_m);
  /// YAML text that fromYaml reads back to exactly these values.
  std::string toYaml() const;
};

/// Odometry in the world (odom) frame: pose in m and rad, velocity in m/s and rad/s, stamp in
/// s (the clock of update()'s stamp).
struct Odometry {
  double x = 0, y = 0, yaw = 0;
  double v = 0, omega = 0;
  double stamp = 0;
};

/// Goal position in the odometry frame, m.
struct Goal {
  double x = 0, y = 0;
};

/// Velocity command: v ≥ 0 m/s (the robot never reverses), ω in rad/s, counter-clockwise.
struct Command {
  double v = 0, omega = 0;
};

/// Outcome of one update(). Every status other than Ok comes with a stop command (0, 0).
enum class NavStatus {
  Ok,                 ///< the policy chose the command
  GoalReached,        ///< within goal_tolerance of the goal: stop
  StaleOdometry,      ///< odometry older than the cloud by more than stale_odometry_s: stop, frame ignored
  StaleCloud,         ///< cloud older than the odometry by more than stale_cloud_s: stop, frame ignored
  TimeWentBackwards,  ///< stamp not after the previous frame's (or odometry stamp decreasing): stop, frame ignored
  PoseJump,           ///< odometry jumped: stop; costmap memory and history cleared, frame ignored
  InvalidInput,       ///< non-finite stamp, pose, velocity or goal (or a failure inside): stop, frame ignored
};
/// "ok", "goal_reached", "stale_odometry", "stale_cloud", "time_went_backwards", "pose_jump",
/// "invalid_input".
const char* toString(NavStatus status);

/// What one update() saw and did.
struct NavDiagnostics {
  NavStatus status = NavStatus::Ok;
  std::string message;                ///< why, for any status but Ok (also notes on Ok: a restarted history)
  int action = -1;                    ///< a = 7·i_v + i_ω, −1 when the policy did not run
  std::vector<float> q_values;        ///< the 28 Q-values (logits for an actor-critic model), empty when the policy did not run
  cv::Mat costmap;                    ///< CV_8UC1 rows x cols (60 x 60), DESIGN.md encoding; empty before the first frame
  std::size_t points_in = 0;          ///< points of the input cloud (NaN included)
  std::size_t points_kept = 0;        ///< points after the filter pipeline
  double goal_distance_m = 0;         ///< ‖goal − pose‖
  double goal_bearing_rad = 0;        ///< goal direction in the robot frame, left positive
  int dropped_frames = 0;             ///< frames missing before this one (from the stamp gap and period)
  bool history_restarted = false;     ///< the frame gap exceeded max_frame_gap_s
  bool recovering = false;            ///< the recovery controller chose the action, not the model
  bool tracking = false;              ///< the passage tracker chose the action, not the model
  bool scanning = false;              ///< the start scan chose the action (the policy did not run)
  double ms_filter = 0, ms_costmap = 0, ms_policy = 0, ms_total = 0;  ///< wall time of this update
};

struct NavResult {
  Command command;
  NavDiagnostics diag;
};

/// The trained policy with its sensing chain: owns the filter pipeline, the rolling costmap,
/// the 3-frame history and the LSTM state, exactly as the simulator's environment and
/// nav::ModelPolicy run them (the same actions for the same clouds, poses and goal).
/// Not thread-safe; one per robot.
class Navigator {
 public:
  /// Loads a model file (docs/model-format.md) and validates the configuration. Throws
  /// NavigatorError for an unreadable model or one that does not fit (map size, state size,
  /// action count, or what nav::ModelPolicy::checkCompatible checks besides), naming the file
  /// and the mismatch.
  Navigator(const std::string& model_path, const NavigatorConfig& config);
  ~Navigator();
  Navigator(Navigator&&) noexcept;
  Navigator& operator=(Navigator&&) noexcept;

  /// One control step. `cloud_camera_frame`: the depth camera's cloud in its optical frame
  /// (organized or not; NaN points allowed; empty is valid and only rolls the map). `odom`:
  /// the robot's odometry closest to the cloud's time. `stamp`: when the cloud was taken, s;
  /// it must increase from call to call. Never throws: problems come back as a status with a
  /// stop command (see NavStatus).
  NavResult update(const pcl::PointCloud<pcl::PointXYZ>& cloud_camera_frame, const Odometry& odom,
                   const Goal& goal, double stamp);
  /// For a new goal: clears the costmap memory, the frame history, the LSTM state and the
  /// time and pose references.
  void reset();
  const NavigatorConfig& config() const;
  /// The rolling costmap after the last accepted frame (for renderings, e.g.
  /// costmap::renderColor); valid until the next non-const call.
  const costmap::LocalCostmap& costmap() const;
  /// The last accepted frame after the filter pipeline, robot frame (x forward, y left, z up).
  const pcl::PointCloud<pcl::PointXYZ>& filteredCloud() const;
  /// The model's architecture (`key=value` lines of docs/model-format.md).
  std::string modelDescription() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A 16-bit depth image (CV_16UC1, millimetres, 0 = invalid; DESIGN.md) to an organized
/// cloud in the camera's optical frame with the configuration's intrinsics; depths outside
/// [min_range_m, max_range_m] become NaN points. Throws NavigatorError if the image's type
/// or size does not match the intrinsics.
void depthImageToCloud(const cv::Mat& depth_mm, const NavigatorConfig& config,
                       pcl::PointCloud<pcl::PointXYZ>& out);

}  // namespace drqn
