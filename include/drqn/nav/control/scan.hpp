/// @file scan.hpp  A look around before the first move: after a reset the robot turns in place
/// once round, toward the goal's side, and on until it faces the goal, so that the costmap holds
/// what lies 0.8-4 m around the start before the policy drives (docs/scan.md).
#pragma once

#include <string>

namespace YAML {
class Node;
}

namespace drqn::nav {

/// Parameters of the start scan (YAML keys in brackets). Off by default.
struct ScanConfig {
  bool enabled = false;    ///< [enabled]
  double turn_deg = 360.0;  ///< [turn] rotation before the turn toward the goal, degrees in [0, 720]
  /// Throws Error naming the field out of its domain.
  void validate() const;
  /// Reads the keys above (absent keys keep their defaults); unknown keys and bad values throw
  /// Error naming the key. Validates.
  static ScanConfig fromYaml(const YAML::Node& node);
  /// The key table (keys.hpp).
  template <class V>
  static void visitKeys(ScanConfig& c, V& v) {
    v("enabled", c.enabled, "", "turn in place once round at the start, then to the goal");
    v("turn", c.turn_deg, "deg", "rotation before the turn to the goal, in [0, 720]");
  }
};

/// The scan's schedule on its own (for controllers that hold their policies themselves, like
/// drqn::Navigator). At the first step after reset() it fixes the direction (left for a goal
/// bearing b ≥ 0, else right) and the length, n = round((turn + |b|) / (0.9 rad/s · period)) steps
/// of turning in place at 0.9 rad/s (actions 6 and 0), which leaves the robot facing the goal.
class StartScan {
 public:
  /// Throws Error for a bad config or period.
  StartScan(const ScanConfig& config, double period_s);
  void reset();
  /// The scan's action for this step (goal bearing in the robot frame, rad), or -1 once the scan
  /// is over (and always when the config is off).
  int step(double goal_bearing_rad);
  /// Whether the last step() returned a scan action.
  bool scanning() const { return scanning_; }
  /// The scan's length in steps, fixed by the first step() after reset() (0 before it).
  int steps() const { return steps_; }
  /// Scan steps taken since reset().
  int doneSteps() const { return done_; }
  const ScanConfig& config() const { return config_; }

 private:
  ScanConfig config_;
  double period_s_ = 0.2;
  bool started_ = false, scanning_ = false;
  int steps_ = 0, done_ = 0, action_ = 6;
};

}  // namespace drqn::nav
