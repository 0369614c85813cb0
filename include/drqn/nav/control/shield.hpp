/// @file shield.hpp  ActionShield: vetoes the actions whose next motion would bring the robot's
/// disk into an OBSTACLE cell of the newest costmap (a safety layer over any policy).
#pragma once

#include "drqn/costmap/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::nav {

/// Parameters of the shield. Off by default: the policies then act as trained.
struct ShieldConfig {
  bool enabled = false;
  double horizon_s = 0.4;  ///< how long each action is held in the check, s (> 0)
  double margin_m = 0.05;  ///< clearance added to the robot radius, m (>= 0)
  /// Throws Error naming the field out of its domain.
  void validate() const;
  /// Keys enabled, horizon, margin; absent keys keep their defaults; unknown keys and bad
  /// values throw Error naming them.
  static ShieldConfig fromYaml(const YAML::Node& node);
  /// The key table (keys.hpp).
  template <class V>
  static void visitKeys(ShieldConfig& c, V& v) {
    v("enabled", c.enabled, "", "act through the action shield: the best action whose motion keeps clear");
    v("horizon", c.horizon_s, "s", "seconds each action is checked ahead");
    v("margin", c.margin_m, "m", "clearance added to the robot radius");
  }
};

/// The check is geometric and static: the costmap is robot-centred and heading-aligned, so for
/// every action (v, ω) of sim's table the cells its swept disk (radius robot_radius + margin,
/// the unicycle arc over the horizon) would come nearer to than the robot now is are listed
/// once. An action is unsafe when one of its cells is OBSTACLE. Turning in place (v = 0) never
/// comes nearer to anything, so at least seven actions are always allowed. UNKNOWN cells do not
/// veto: the policy weighs them.
class ActionShield {
 public:
  /// Throws Error for a bad config or costmap config.
  ActionShield(const ShieldConfig& config, const costmap::CostmapConfig& costmap, double robot_radius_m);

  const ShieldConfig& config() const { return config_; }
  /// Bit a set: action a is unsafe on `map` (rows*cols uint8 values, DESIGN.md encoding).
  std::uint32_t unsafe(const std::uint8_t* map) const;
  /// The action of highest value among the safe ones (lowest index on ties); `values` holds
  /// one value per action.
  static int best(const float* values, std::uint32_t unsafe_mask);
  /// Number of cells listed for action a (for tests and docs).
  std::size_t cellCount(int action) const { return cells_.at(static_cast<std::size_t>(action)).size(); }

 private:
  ShieldConfig config_;
  std::array<std::vector<std::uint32_t>, 28> cells_;
};

}  // namespace drqn::nav
