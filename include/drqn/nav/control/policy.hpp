/// @file policy.hpp  Driving policies over the simulator's observations: a trained Q-network,
/// the straight-to-goal heuristic (how hard is a scenario?) and scripted action lists.
#pragma once

#include "drqn/nav/control/controller.hpp"
#include "drqn/nav/control/recovery.hpp"
#include "drqn/nav/control/scan.hpp"
#include "drqn/nav/control/shield.hpp"
#include "drqn/nav/control/waypoint.hpp"
#include "drqn/rl/network.hpp"
#include "drqn/rl/policy.hpp"
#include "drqn/perception/perception.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace drqn::nav {

/// Thrown for bad input: a model that does not fit the environment, a bad action list.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Who chose a step's action: the policy itself, a fallback controller (RecoveryPolicy), the
/// passage tracker (WaypointPolicy with a TrackerConfig) or the start scan (ScanPolicy).
enum class Driver : std::uint8_t { Policy = 0, Fallback = 1, Tracker = 2, Scan = 3 };
/// "policy", "fallback", "tracker", "scan".
const char* toString(Driver driver);

/// One action a = 7·i_v + i_ω per observation. Stateful within an episode (reset() starts one);
/// clone() gives an independent copy for another thread.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual void reset() = 0;
  virtual int act(const perception::Observation& observation) = 0;
  /// The costmap the next observation was sensed with, given before act() by loops that have
  /// it (evaluation, the navigator); it must outlive that act(). Wrappers pass it on; only a
  /// WaypointPolicy with WaypointConfig::fine uses it. No-op by default.
  virtual void sense(const costmap::LocalCostmap& map) { (void)map; }
  virtual std::unique_ptr<Policy> clone() const = 0;
  virtual std::string name() const = 0;
  /// Who chose the last act()'s action; a wrapper answers for itself or asks what it wraps.
  virtual Driver driver() const { return Driver::Policy; }
  /// The caller overrode the last action with a turn of its own (the Navigator's turn toward
  /// the goal): that is no stall, a recovery's progress window starts again. Wrappers pass it
  /// on; no-op by default.
  virtual void restartProgress() {}
};

/// Turns toward the goal and drives: ω is the goal bearing per second rounded to the nearest
/// action value (at most ±0.9 rad/s); v = 0.6 m/s within 20° of the goal direction, 0.2 m/s
/// within 45°, else 0 (turn in place). Blind to obstacles: a measure of scenario difficulty.
class GreedyGoalPolicy : public Policy {
 public:
  /// The action of that rule for a target at `bearing_rad` (counter-clockwise from the heading).
  static int actionToward(double bearing_rad);
  void reset() override {}
  int act(const perception::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override { return std::make_unique<GreedyGoalPolicy>(*this); }
  std::string name() const override { return "greedy"; }
};

/// Plays a fixed list of actions, then repeats the last one.
class ScriptedPolicy : public Policy {
 public:
  /// Throws Error for an empty list or an action outside [0, 27].
  explicit ScriptedPolicy(std::vector<int> actions);
  void reset() override { next_ = 0; }
  int act(const perception::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override { return std::make_unique<ScriptedPolicy>(*this); }
  std::string name() const override { return "scripted"; }

 private:
  std::vector<int> actions_;
  std::size_t next_ = 0;
};

/// What a model file records about its training (metadata keys, docs/model-format.md).
struct ModelInfo {
  std::string agent = "dqn";  ///< `agent`: dqn (DRQN / DQN) or ppo
  bool stored_state = false;  ///< `stored_state=1`: act with the LSTM state carried (R2D2)
  /// Whether the sensing below is known: true for every model file (a file without the
  /// costmap keys predates the 2D option and was trained on the full 3D costmap), false for a
  /// network built in memory, which is then not checked.
  bool sensing_known = false;
  bool slice_2d = false;             ///< `costmap.slice_2d=1`: trained on the 2D-slice costmap
  double slice_min_height_m = 0.0;   ///< `costmap.slice_min_height`
  double slice_max_height_m = 0.0;   ///< `costmap.slice_max_height`
  /// `pipeline.sor_k`, `pipeline.sor_std`: the outlier filter the model was trained with
  /// (files without the keys: the defaults 50 and 1.0).
  int sor_k = 50;
  double sor_std = 1.0;
  /// `pipeline.rescue_neighbors`, `pipeline.rescue_radius`: the radius rescue of the outlier
  /// filter (docs/pointcloud.md); absent (rescue_known false): the environment's default.
  bool rescue_known = false;
  int rescue_neighbors = 0;
  double rescue_radius_m = pointcloud::PipelineConfig{}.rescue_radius_m;
  /// `shield=1` with `shield.horizon`, `shield.margin`: trained acting through the action
  /// shield, which ModelPolicy::load then switches on.
  ShieldConfig shield;
  /// `waypoints=1` with `waypoints.*`: trained steered by the waypoint planner
  /// (docs/waypoints.md), which drqn-eval then switches on.
  WaypointConfig waypoints;
  /// `tracker=1` with `tracker.*`: trained with the passage tracker taking the narrow stretches,
  /// which drqn-eval then switches on.
  TrackerConfig tracker;
  /// The whole controller the model was trained or tuned in: `controller.*` keys (every key
  /// of ControllerConfig), or for older files the planner, tracker and shield above.
  ControllerConfig controller;
};

/// Reads ModelInfo from a model file's metadata text (unknown keys are ignored).
ModelInfo modelInfoFromMetadata(const std::string& metadata);
/// The sensing keys of ModelInfo for `costmap` and `pipeline` as metadata lines (what
/// drqn-train writes).
std::string sensingMetadata(const costmap::CostmapConfig& costmap, const pointcloud::PipelineConfig& pipeline);
/// The sensing of ModelInfo as an environment YAML map (costmap slice, outlier filter; the
/// rescue only when recorded), for EnvConfig::fromYaml: what the model is evaluated with.
std::string sensingYaml(const ModelInfo& info);
/// The shield keys of ModelInfo as metadata lines (empty when the shield is off).
std::string shieldMetadata(const ShieldConfig& shield);

/// Greedy actions of a trained network on the newest costmap of each observation and the
/// goal/velocity state; the network keeps its own frame history. Q-networks (DRQN, 3-frame or
/// 1-frame DQN): argmax of the Q-values; actor-critics (PPO): argmax of the policy logits.
class ModelPolicy : public Policy {
 public:
  /// carry_state: the R2D2 acting mode, for networks trained with stored states.
  explicit ModelPolicy(rl::Network<float> network, bool carry_state = false);
  ModelPolicy(rl::Network<float> network, const ModelInfo& info);
  /// Reads a model file (docs/model-format.md) and its metadata: acts in carry mode when the
  /// model was trained with stored states, through the shield when it was trained with one
  /// (call setShield to change that once checkCompatible/applySensing know the environment).
  /// Throws rl's FormatError naming the file.
  static ModelPolicy load(const std::string& path);

  /// Throws Error unless the network reads maps of the environment's costmap size, a 4-value
  /// state and 28 actions, and (models from files) the environment's costmap marks what the
  /// model was trained on: the 2D slice with the same band, or the full 3D costmap.
  void checkCompatible(const perception::SensingConfig& env) const;
  /// Sets the environment's sensing to the model's (the 2D slice, the outlier filter's k and
  /// sigma multiplier); no change when the sensing is not known.
  void applySensing(perception::SensingConfig& env) const;

  /// Acts through `shield` from now on (the best safe action, docs/shield.md); nullopt: the
  /// network's own argmax.
  void setShield(std::optional<ActionShield> shield) { shield_ = std::move(shield); }
  const std::optional<ActionShield>& shield() const { return shield_; }

  void reset() override { policy_.reset(); }
  int act(const perception::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override;
  std::string name() const override { return "model"; }
  const rl::QPolicy& qPolicy() const { return policy_; }
  const ModelInfo& info() const { return info_; }

 private:
  rl::QPolicy policy_;
  ModelInfo info_;
  std::optional<ActionShield> shield_;
};

/// Steers `inner` by a WaypointSteering: every observation's goal bearing becomes the
/// waypoint's before `inner` acts on it (the global-planner / local-controller split of ROS
/// navigation, on the robot's own map). Works with any policy.
class WaypointPolicy : public Policy {
 public:
  /// Throws Error for a bad config or costmap config, or a null inner policy.
  WaypointPolicy(std::unique_ptr<Policy> inner, const WaypointConfig& config, const costmap::CostmapConfig& map);
  WaypointPolicy(const WaypointPolicy& other);

  void reset() override;
  /// Lets a TrackerConfig's path tracker drive through narrow passages (the inner policy
  /// still sees every observation). Throws Error for a bad config.
  void setTracker(const TrackerConfig& tracker) { steering_.setTracker(tracker); }
  int act(const perception::Observation& observation) override;
  void sense(const costmap::LocalCostmap& map) override {
    steering_.sense(map);
    inner_->sense(map);
  }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<WaypointPolicy>(*this); }
  std::string name() const override { return inner_->name() + "+waypoints"; }
  void restartProgress() override { inner_->restartProgress(); }
  /// The robot's heading (rad, odometry frame) for the next act(): a real robot's odometry.
  /// Without it the episode map's axes follow ω · period from the first step (the simulator's
  /// loops). Used by the coarse planner only (the fine one reads the sensed costmap's).
  void setHeading(double heading_rad) { heading_ = heading_rad; }
  /// Forgets the episode map and the path (a new goal), keeping the inner policy's state.
  void restartPlan() { steering_.reset(); }
  /// The tracker, or whoever drove inside.
  Driver driver() const override { return tracked_ ? Driver::Tracker : inner_->driver(); }
  /// Whether the last act() returned the passage tracker's action.
  bool tracked() const { return tracked_; }
  const Policy& inner() const { return *inner_; }
  const WaypointSteering& steering() const { return steering_; }

 private:
  std::unique_ptr<Policy> inner_;
  WaypointSteering steering_;
  bool tracked_ = false;
  std::optional<double> heading_;
};

/// Acts with `primary` until the goal distance (observation.state[0]) has fallen by less than
/// progress_m over window_steps steps, then with `fallback` for fallback_steps steps, and so
/// on. Both policies see every observation (a recurrent primary keeps its frame history while
/// the fallback drives); only the active one's action is returned. Deterministic.
class RecoveryPolicy : public Policy {
 public:
  /// Throws Error for a bad config or a null policy.
  RecoveryPolicy(std::unique_ptr<Policy> primary, std::unique_ptr<Policy> fallback, const RecoveryConfig& config);
  RecoveryPolicy(const RecoveryPolicy& other);

  void reset() override;
  int act(const perception::Observation& observation) override;
  void sense(const costmap::LocalCostmap& map) override {
    primary_->sense(map);
    fallback_->sense(map);
  }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<RecoveryPolicy>(*this); }
  std::string name() const override { return primary_->name() + "+recovery"; }
  void restartProgress() override {
    monitor_.reset();
    primary_->restartProgress();
  }
  Driver driver() const override { return recovering() ? Driver::Fallback : primary_->driver(); }

  const RecoveryConfig& config() const { return monitor_.config(); }
  /// With a shield, a primary action the shield vetoes on the newest map (of geometry `map`) is
  /// replaced by the fallback's as well (the fallback checks its own motions); nullopt: stalls
  /// only.
  void setShield(std::optional<ActionShield> shield, const costmap::CostmapConfig& map = {});
  const Policy& primary() const { return *primary_; }
  const Policy& fallback() const { return *fallback_; }
  /// Whether the last act() returned the fallback's action.
  bool recovering() const { return monitor_.recovering(); }
  /// Number of times the fallback took over in this episode (stalls).
  int recoveries() const { return monitor_.recoveries(); }
  /// Number of primary actions the shield replaced in this episode.
  int vetoes() const { return vetoes_; }

 private:
  std::unique_ptr<Policy> primary_, fallback_;
  StallMonitor monitor_;
  std::optional<ActionShield> shield_;
  int map_cells_ = 60;
  int vetoes_ = 0;
};

/// The rl view of the newest map of an observation (borrowed pointers into it).
rl::Frame newestFrame(const perception::Observation& observation, int map_rows, int map_cols);

/// Turns in place by a StartScan after every reset(), then acts with `inner`. The inner policy
/// does not see the scan's observations: it starts on the first one after the scan, with the
/// costmap's memory holding what the scan saw (a recurrent network's frame history and a
/// waypoint planner's episode map start there; a recovery monitor does not count the scan as a
/// stall). Deterministic.
class ScanPolicy : public Policy {
 public:
  /// Throws Error for a bad config or period, or a null inner policy.
  ScanPolicy(std::unique_ptr<Policy> inner, const ScanConfig& config, double period_s);
  ScanPolicy(const ScanPolicy& other);

  void reset() override;
  int act(const perception::Observation& observation) override;
  void sense(const costmap::LocalCostmap& map) override { inner_->sense(map); }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<ScanPolicy>(*this); }
  std::string name() const override { return inner_->name() + "+scan"; }
  void restartProgress() override { inner_->restartProgress(); }
  Driver driver() const override { return scan_.scanning() ? Driver::Scan : inner_->driver(); }
  const Policy& inner() const { return *inner_; }
  const StartScan& scan() const { return scan_; }

 private:
  std::unique_ptr<Policy> inner_;
  StartScan scan_;
};

}  // namespace drqn::nav
