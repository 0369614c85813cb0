/// @file env.hpp  The Gymnasium-like environment: reset(seed) / step(action) over a World
/// with the real sensing pipeline (raycast -> point-cloud filters -> local costmap ->
/// frame stack), the paper's reward and episode rules.
#pragma once

#include "drqn/costmap/costmap.hpp"
#include "drqn/perception/perception.hpp"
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

/// Everything an environment needs: the robot's sensing (perception::SensingConfig: robot,
/// camera, pipeline, costmap, frame_stack; the pipeline's threads must be 1 here, for
/// determinism: parallelism is per env) and the simulator's own keys. Defaults are
/// docs/design.md's; a YAML map's `camera` and `pipeline` keys change these defaults key by key.
struct EnvConfig : perception::SensingConfig {
  NoiseConfig noise;
  RewardConfig reward;
  int max_steps = 200;          ///< truncation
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

using perception::defaultCamera;
using perception::defaultPipeline;
using perception::Observation;
using perception::observationState;
using perception::Perception;
using perception::PerceptionTiming;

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
