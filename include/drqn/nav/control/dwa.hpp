/// @file dwa.hpp  The Dynamic Window Approach (Fox, Burgard, Thrun 1997) as a driving policy:
/// a classical local planner on the same local costmap the network sees, choosing among the
/// robot's 28 discrete actions. The baseline users would pick instead of a learned policy.
#pragma once

#include "drqn/costmap/types.hpp"
#include "drqn/nav/control/policy.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::nav {

/// Parameters of DwaPolicy (YAML keys in brackets, docs/training.md "Baselines"). The default
/// weights were chosen by a small sweep on seeds disjoint from the evaluation seeds.
///
/// Each command (v, ω) of the dynamic window is scored (Fox, Burgard, Thrun 1997)
///   G(v, ω) = heading_weight·heading + clearance_weight·clearance + velocity_weight·velocity,
/// each term in [0, 1]:
///   heading   = 1 − |angle between the robot's heading at the end of the rollout (the command
///               held for horizon_s) and the direction from there to the goal| / π; 1 when the
///               rollout reaches the goal (within goal_tolerance_m);
///   clearance = Fox et al.'s dist(v, ω): the arc length the robot can drive along the
///               command's curve before its disk (robot_radius_m + safety_margin_m) touches an
///               obstacle cell (or an UNKNOWN one, see `unknown`), searched up to and divided by
///               free_path_cap_m; 0 for turning in place (no curve to follow);
///   velocity  = v / 0.6 m/s.
/// A command is admissible when, in addition, no sample of its rollout (every sim_step_s over
/// horizon_s) comes nearer than robot_radius_m + safety_margin_m to an obstacle cell (distance
/// from the centre to the cell's square): the rule of ROS's base_local_planner, which is
/// stricter than Fox et al.'s braking-distance condition. Turning in place (v = 0) never moves
/// the circular footprint and is always admissible. The best admissible command with v > 0 is
/// chosen; only when there is none does the robot turn in place (recovery_rotation) or, with
/// recovery off, take the best command with v = 0 (standing still facing the goal).
struct DwaConfig {
  double horizon_s = 1.5;         ///< [horizon] rollout length, s
  double sim_step_s = 0.05;       ///< [sim_step] rollout sampling, s
  double robot_radius_m = 0.25;   ///< [robot_radius] the footprint (DESIGN.md)
  double safety_margin_m = 0.05;  ///< [safety_margin] extra clearance every sample needs, m
  double free_path_cap_m = 3.0;   ///< [free_path_cap] the clearance term's search length, m
  double heading_weight = 1.0;    ///< [heading_weight]
  double clearance_weight = 0.4;  ///< [clearance_weight]
  double velocity_weight = 0.4;   ///< [velocity_weight]
  /// [linear_accel], [angular_accel]: the dynamic window |v − v_now| ≤ linear_accel·period_s,
  /// |ω − ω_now| ≤ angular_accel·period_s. The simulated robot reaches any command within one
  /// period (ideal unicycle), so the defaults admit all 28 actions.
  double linear_accel = 3.0;      ///< m/s²
  double angular_accel = 9.0;     ///< rad/s²
  double period_s = 0.2;          ///< [period] control period (DESIGN.md)
  /// [unknown] what UNKNOWN cells are to the planner: `free` (ignored), `clearance` (they end
  /// the free path of the clearance term like obstacles, so known-free space is preferred, but
  /// do not make a command inadmissible) or `obstacle` (they also block; the camera's blind zone
  /// in front of the robot then stops every forward command until it has been seen).
  enum class Unknown { Free, Clearance, Obstacle };
  Unknown unknown = Unknown::Clearance;
  /// [unknown_free_radius] in `obstacle` mode, UNKNOWN cells whose centre is nearer than this to
  /// the robot's centre are treated as in `clearance` mode: the camera's blind zone (nothing
  /// nearer than 0.8 m depth is ever seen), which would otherwise block every start, m.
  double unknown_free_radius_m = 0.0;
  double goal_tolerance_m = 0.3;  ///< [goal_tolerance] a rollout this near the goal reaches it
  /// [recovery_rotation] when no command with v > 0 is admissible (a dead end), turn in place
  /// at the largest rate, keeping the direction (toward the goal's side at its start) until a
  /// forward command is admissible again, instead of standing still. The usual recovery of
  /// planners built on DWA (ROS's rotate recovery).
  bool recovery_rotation = true;

  /// Throws Error naming the first bad field.
  void validate() const;
  /// Reads the keys above from a map (absent keys keep their defaults); unknown keys and bad
  /// values throw Error naming the key. Validates.
  static DwaConfig fromYaml(const YAML::Node& node);
  /// Reads a YAML file holding the map (or a `dwa:` map inside it). Throws Error naming the file.
  static DwaConfig load(const std::string& path);
};

/// The score of one action in the last plan.
struct DwaCandidate {
  int action = 0;
  double v_mps = 0.0, w_radps = 0.0;
  bool in_window = false;   ///< reachable from the current velocity
  bool admissible = false;  ///< in the window and its rollout is collision-free
  bool reaches_goal = false;
  double free_path_m = 0.0;  ///< arc length before contact (Fox's dist), at most free_path_cap_m
  double min_distance_m = 0.0;  ///< nearest obstacle-cell distance from the centre over the rollout
  double heading = 0.0, clearance = 0.0, velocity = 0.0;  ///< the terms, each in [0, 1]
  double score = 0.0;
};

/// DWA over the newest costmap of each observation, the goal (distance, bearing) and the
/// current velocity of its state. Deterministic; ties go to the lowest action index.
class DwaPolicy : public Policy {
 public:
  /// `map`: the costmap geometry the observations use (size, resolution; DESIGN.md layout).
  /// Throws Error for a bad configuration.
  explicit DwaPolicy(const DwaConfig& config = {}, const costmap::CostmapConfig& map = {});

  void reset() override;
  int act(const perception::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override { return std::make_unique<DwaPolicy>(*this); }
  std::string name() const override { return "dwa"; }

  /// The planner on a bare costmap image: rows()·cols() uint8, row-major, DESIGN.md encoding
  /// and orientation (row 0 ahead, column 0 left); state = [goal distance m, goal bearing rad,
  /// v m/s, ω rad/s]. Returns the action index a = 7·i_v + i_ω. Throws Error for a bad state.
  int plan(const std::uint8_t* map, const std::array<float, 4>& state);
  /// Every action's evaluation in the last plan(), in action order (28 entries).
  const std::vector<DwaCandidate>& candidates() const { return candidates_; }
  /// True when the last plan() found no admissible forward command (dead end).
  bool recovering() const { return recovery_dir_ != 0; }
  const DwaConfig& config() const { return config_; }

 private:
  DwaConfig config_;
  int cells_ = 60;
  double resolution_m_ = 0.1;
  int recovery_dir_ = 0;  // 0: not recovering; ±1: turning left / right in place
  std::vector<DwaCandidate> candidates_;
  // cell centres (robot frame, m) of the last plan: blocking, UNKNOWN (clearance mode), and
  // those of each near one command's curve
  std::vector<std::array<double, 2>> obstacles_, unknown_, near_, near_unknown_;
};

/// The recovery controller `config.controller` names (docs/recovery.md), on costmaps of
/// geometry `map`: DwaPolicy with `dwa`, or GreedyGoalPolicy.
std::unique_ptr<Policy> makeRecoveryController(const RecoveryConfig& config, const costmap::CostmapConfig& map,
                                               const DwaConfig& dwa = {});

}  // namespace drqn::nav
