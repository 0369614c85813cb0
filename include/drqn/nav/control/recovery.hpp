/// @file recovery.hpp  The stall rule of recovery: a fallback controller takes the wheel while
/// the main policy makes no progress toward the goal (the recovery behaviours of ROS
/// navigation). RecoveryPolicy (policy.hpp) applies it to any two policies.
#pragma once

#include <deque>

namespace YAML {
class Node;
}

namespace drqn::nav {

/// Parameters of RecoveryPolicy (docs/recovery.md; YAML keys in brackets). Off by default.
struct RecoveryConfig {
  bool enabled = false;  ///< [enabled]
  /// [window] The robot is stuck when its goal distance fell by less than progress_m over the
  /// last `window_steps` steps of the main policy (25 steps: 5 s at 5 Hz).
  int window_steps = 25;
  double progress_m = 0.3;  ///< [progress] m (> 0)
  /// [steps] Once stuck, the fallback drives this many steps; the window then starts afresh.
  int fallback_steps = 15;
  /// [controller] The fallback: `dwa` (DwaPolicy with its defaults, obstacle-aware) or
  /// `greedy` (GreedyGoalPolicy, straight to the goal or waypoint, blind).
  enum class Controller { Dwa, Greedy };
  Controller controller = Controller::Dwa;
  /// [shield] The fallback also drives when the action shield (the controller's shield
  /// horizon and margin) vetoes the policy's action on the newest map.
  bool on_veto = false;
  /// Throws nav::Error naming the field out of its domain.
  void validate() const;
  /// Reads the keys above from a map (absent keys keep their defaults); unknown keys and bad
  /// values throw Error naming the key. Validates.
  static RecoveryConfig fromYaml(const YAML::Node& node);
  /// The key table (keys.hpp).
  template <class V>
  static void visitKeys(RecoveryConfig& c, V& v) {
    v("enabled", c.enabled, "", "hand the wheel to a fallback controller while the goal distance stalls");
    v.choice("controller", c.controller, {{"dwa", Controller::Dwa}, {"greedy", Controller::Greedy}},
             "the fallback: DWA (obstacle-aware) or straight to the goal or waypoint");
    v("window", c.window_steps, "steps", "steps over which the goal distance must fall by `progress`");
    v("progress", c.progress_m, "m", "progress expected per window");
    v("steps", c.fallback_steps, "steps", "steps the fallback drives once stuck");
    v("shield", c.on_veto, "", "the fallback also drives when the action shield vetoes the policy's action");
  }
};

/// `dwa` or `greedy`.
const char* toString(RecoveryConfig::Controller controller);

/// The stall rule of RecoveryPolicy on its own (for controllers that hold their policies
/// themselves, like drqn::Navigator): fed one goal distance per step, it says which steps the
/// fallback drives.
class StallMonitor {
 public:
  /// Throws Error for a bad config.
  explicit StallMonitor(const RecoveryConfig& config);
  void reset();
  /// Feeds one step's goal distance, m; true when the fallback drives this step.
  bool step(double goal_distance_m);
  const RecoveryConfig& config() const { return config_; }
  /// Whether the last step() returned true.
  bool recovering() const { return recovering_; }
  /// Number of stalls (fallback take-overs) since reset().
  int recoveries() const { return recoveries_; }

 private:
  RecoveryConfig config_;
  std::deque<double> distances_;  // goal distances of the current window, oldest first
  int fallback_left_ = 0;
  bool recovering_ = false;
  int recoveries_ = 0;
};

}  // namespace drqn::nav
