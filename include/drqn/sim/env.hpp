/// @file env.hpp  The Gymnasium-like environment: reset(seed) / step(action) over a World
/// with the real sensing pipeline (raycast -> point-cloud filters -> local costmap ->
/// frame stack), the paper's reward and episode rules.
#pragma once

#include "drqn/costmap/costmap.hpp"
#include "drqn/pointcloud/camera.hpp"
#include "drqn/pointcloud/pipeline.hpp"
#include "drqn/sim/camera.hpp"
#include "drqn/sim/robot.hpp"
#include "drqn/sim/scenario.hpp"
#include "drqn/sim/world.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::sim {

/// Reward of DESIGN.md: r = r_goal + r_collision + r_safety + r_step with
/// r_goal = goal_reward if ||p_t - p_g|| < goal_tolerance_m else
///          progress_gain * (||p_{t-1} - p_g|| - ||p_t - p_g||);
/// r_collision = collision_reward on collision, else 0;
/// r_safety = -safety_gain * (d_{t-1} - d_t) while d_t < safety_active_below_m, else 0
///            (d = World::clearance; +infinity applies it always);
/// r_step = step_reward.
struct RewardConfig {
  double goal_reward = 500.0;
  double goal_tolerance_m = 0.3;
  double progress_gain = 200.0;
  double collision_reward = -500.0;
  double safety_gain = 100.0;
  double safety_active_below_m = 1.0;
  double step_reward = -5.0;
  void validate() const;
  /// Keys goal, goal_tolerance, progress_gain, collision, safety_gain, safety_below, step.
  static RewardConfig fromYaml(const YAML::Node& node);
};

/// Where episodes come from: a generated family at a curriculum level (the scenario seed is
/// the reset seed), or one fixed scenario.
struct ScenarioSource {
  Family family = Family::Random;
  int level = 0;
  RandomScenarioConfig random;
  std::optional<Scenario> fixed;
};

/// The simulated robot's camera: pointcloud::DepthCamera's 80 x 60 Kinect v1-like view (57 x 43
/// degrees, 0.8-4.0 m) 0.60 m above the floor, pitched 5 degrees down (docs/design.md,
/// "Sensing": the shelf slabs and table tops a 15-degree pitch never sees from near).
inline pointcloud::DepthCamera defaultCamera() {
  pointcloud::DepthCamera c;
  c.mount.pitch_rad = 5.0 * 3.14159265358979323846 / 180.0;
  return c;
}
/// The simulated robot's filter pipeline: the paper's, with the outlier filter's radius rescue
/// keeping voxels that 2 voxels within 0.075 m support (thin rows: a table top's edge).
inline pointcloud::PipelineConfig defaultPipeline() {
  pointcloud::PipelineConfig p;
  p.rescue_neighbors = 2;
  return p;
}

/// Everything an environment needs. Defaults are docs/design.md's; a YAML map's `camera` and
/// `pipeline` keys change these defaults key by key.
struct EnvConfig {
  RobotConfig robot;
  pointcloud::DepthCamera camera = defaultCamera();  ///< 80 x 60, 57 x 43 degrees, 0.8-4.0 m, 0.60 m / 5 degrees
  NoiseConfig noise;
  pointcloud::PipelineConfig pipeline = defaultPipeline();  ///< threads must be 1 (determinism; parallelism is per env)
  costmap::CostmapConfig costmap;
  RewardConfig reward;
  int max_steps = 200;          ///< truncation
  int frame_stack = 3;          ///< costmaps per observation
  int collision_substeps = 4;   ///< collision tests along each control period's arc
  ScenarioSource scenario;

  /// Throws Error on bad values or inconsistencies (costmap robot radius or pipeline height
  /// different from the robot's, pipeline threads != 1).
  void validate() const;
  /// Reads robot {radius, height, period}, camera, noise, pipeline, costmap, reward,
  /// max_steps, frame_stack, collision_substeps, scenario {family, level, file, random}.
  /// `base_dir` resolves a relative scenario file. Unknown keys throw Error naming them.
  static EnvConfig fromYaml(const YAML::Node& node, const std::string& base_dir = ".");
};

/// The observation of one step, a plain struct.
struct Observation {
  /// frame_stack x rows x cols uint8 costmap images (DESIGN.md encoding), frame-major,
  /// oldest first, each row-major.
  std::vector<std::uint8_t> maps;
  /// [goal distance (m), goal bearing (rad, atan2 in the robot frame, left positive),
  ///  linear velocity (m/s), angular velocity (rad/s)].
  std::array<float, 4> state{};
};

/// The state part of an observation: [goal distance, goal bearing in the robot frame, v, ω]
/// for a robot at `pose` with a goal at (goal_x_m, goal_y_m) and velocity `velocity`.
std::array<float, 4> observationState(const Pose2D& pose, double goal_x_m, double goal_y_m,
                                      const Velocity& velocity);

/// Wall time of the stages of Perception::update, milliseconds.
struct PerceptionTiming {
  double filter_ms = 0.0;   ///< camera -> robot frame and the filter pipeline
  double costmap_ms = 0.0;  ///< costmap update and the history push
};

/// The sensing chain of one robot, shared by Env (a simulated camera) and drqn::Navigator (a
/// real one): a cloud in the camera's optical frame -> robot frame (the camera mount) -> the
/// filter pipeline -> the rolling costmap at the odometry pose -> the last frame_stack costmap
/// images; and the observation built from them. Not thread-safe; movable.
class Perception {
 public:
  /// Throws (pointcloud or costmap Error) for an invalid camera, pipeline or costmap, Error
  /// for frame_stack < 1.
  Perception(const pointcloud::DepthCamera& camera, const pointcloud::PipelineConfig& pipeline,
             const costmap::CostmapConfig& costmap, int frame_stack);

  /// Forgets the costmap memory and the image history.
  void reset();
  /// Forgets the image history only: the next update() fills every slot with its image.
  void restartHistory();
  /// One reading: `cloud_camera` in the optical frame (NaN points allowed, empty valid), taken
  /// at odometry pose `pose` and time `stamp_s` (non-decreasing). Throws costmap::Error, with
  /// the costmap and history unchanged, on a non-finite pose or stamp or a decreasing stamp.
  void update(const pointcloud::Cloud& cloud_camera, const Pose2D& pose, double stamp_s);
  /// True once update() has run since construction, reset() or restartHistory().
  bool hasFrames() const { return frame_head_ >= 0; }
  /// The history (oldest first, missing older frames repeat the first one) and the state of
  /// observationState(); maps are empty before the first update().
  Observation observation(const Pose2D& pose, double goal_x_m, double goal_y_m,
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

/// The reward terms of one step, separately.
struct RewardTerms {
  double goal = 0.0;
  double collision = 0.0;
  double safety = 0.0;
  double step = 0.0;
  double total() const { return goal + collision + safety + step; }
};

/// What happened in one step.
struct StepInfo {
  bool collision = false;
  bool success = false;
  bool timeout = false;
  int step = 0;                  ///< steps taken in this episode, including this one
  double goal_distance_m = 0.0;  ///< ||p_t - p_g||
  double clearance_m = 0.0;      ///< d_t: robot boundary to nearest obstacle
  RewardTerms terms;
  Pose2D pose;                   ///< pose after the step (where the collision happened, if any)
  Velocity velocity;             ///< the commanded velocity of this step
};

/// Result of step(): Gymnasium's (observation, reward, terminated, truncated, info).
struct StepResult {
  Observation observation;
  double reward = 0.0;
  bool terminated = false;  ///< success or collision
  bool truncated = false;   ///< max_steps reached without termination
  StepInfo info;
};

/// One environment. Deterministic: the same seed (and the same actions) give byte-identical
/// observations and rewards. Not thread-safe; use one per thread (VectorEnv does).
class Env {
 public:
  /// Validates the configuration (throws Error).
  explicit Env(const EnvConfig& config = {});
  ~Env();
  Env(Env&&) noexcept;
  Env& operator=(Env&&) noexcept;

  const EnvConfig& config() const { return config_; }

  /// Starts an episode: the scenario from the configured source with this seed (the fixed
  /// scenario if there is one), the sensor noise stream seeded from it as well.
  Observation reset(std::uint64_t seed);
  /// Starts an episode in a given scenario; `seed` seeds the sensor noise.
  Observation reset(const Scenario& scenario, std::uint64_t seed);
  /// One control period with action a in [0, 27] (throws Error otherwise, or if the episode
  /// has ended or reset() was never called).
  StepResult step(int action);

  /// Curriculum: the level used by later reset(seed) calls of the random family.
  void setLevel(int level);
  int level() const { return config_.scenario.level; }

  bool episodeOver() const { return done_; }
  const Scenario& scenario() const;
  const World& world() const;
  Pose2D pose() const { return pose_; }
  Velocity velocity() const { return velocity_; }
  int steps() const { return steps_; }
  double time() const { return time_s_; }
  /// The costmap after the last sensing.
  const costmap::LocalCostmap& costmap() const;
  /// Last depth image (metres, 0 = invalid), its cloud in the camera's optical frame
  /// (organized, NaN = invalid pixel), last filtered cloud (robot frame).
  const std::vector<float>& lastDepth() const { return depth_m_; }
  const pointcloud::Cloud& lastCameraCloud() const { return cloud_cam_; }
  const pointcloud::Cloud& lastFilteredCloud() const { return perception_.filteredCloud(); }
  /// The observation of the current state (the one last returned).
  Observation observation() const;

 private:
  void sense();

  EnvConfig config_;
  std::optional<Scenario> scenario_;
  std::unique_ptr<World> world_;
  RaycastCamera camera_;
  Perception perception_;
  Rng noise_rng_;
  Pose2D pose_;
  Velocity velocity_;
  int steps_ = 0;
  double time_s_ = 0.0;
  double prev_goal_distance_ = 0.0;
  double prev_clearance_ = 0.0;
  bool done_ = true;
  std::vector<float> depth_m_;
  std::vector<std::uint16_t> depth_mm_;
  pointcloud::Cloud cloud_cam_;
};

}  // namespace drqn::sim
