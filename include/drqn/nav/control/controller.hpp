/// @file controller.hpp  What sits between the network and the wheels, as one configuration:
/// the waypoint planner, the passage tracker, the recovery controller, the start scan and the
/// action shield (docs/controller.md), and the one function that builds that stack around a
/// policy. Presets under data/controllers/: `none` (the network alone) and `hybrid`.
#pragma once

#include "drqn/nav/control/recovery.hpp"
#include "drqn/nav/control/scan.hpp"
#include "drqn/nav/control/shield.hpp"
#include "drqn/nav/control/waypoint.hpp"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::nav {

class Policy;
class ModelPolicy;
class WaypointPolicy;
class RecoveryPolicy;
class ScanPolicy;
struct DwaConfig;

/// The `controller:` schema (YAML sections in brackets; every key optional, defaults off).
struct ControllerConfig {
  WaypointConfig planner;   ///< [planner] the grid planner on the robot's own map
  TrackerConfig tracker;    ///< [tracker] the path tracker through narrow passages (needs the planner)
  RecoveryConfig recovery;  ///< [recovery] a fallback controller while the goal distance stalls
  ScanConfig scan;          ///< [scan] a look around on the spot before the first move
  ShieldConfig shield;      ///< [shield] the network acts through the action shield

  /// Whether anything sits between the network and the wheels.
  bool any() const { return planner.enabled || tracker.enabled || recovery.enabled || scan.enabled || shield.enabled; }
  /// Throws Error naming the first key out of its domain or inconsistent (a tracker without
  /// the planner, recovery.shield without a shield's geometry is fine).
  void validate() const;

  /// Reads a `controller:` map (or a map holding one under `controller`) onto this config:
  /// absent keys keep their values. Unknown keys and bad values throw Error naming
  /// `where`, the section, the key and the line.
  void merge(const YAML::Node& node, const std::string& where = "controller");
  /// Sets one key, `section.key=value` (e.g. `planner.inflation=0.25`, `tracker.enabled=true`).
  /// Throws Error for an unknown key or a bad value, naming it.
  void set(const std::string& assignment);
  /// The whole config as a `controller:` YAML map, every key.
  std::string toYaml() const;
  /// Every key as `controller.<section>.<key>=<value>` lines (model metadata).
  std::string toMetadata() const;
  /// The key table: `section.key`, the default, its unit or choices, its meaning.
  static std::vector<std::array<std::string, 4>> keyTable();

  /// A preset by name (`none`, `hybrid`: data/controllers/NAME.yaml, built into the library)
  /// or a YAML file's path. Throws Error naming the preset or the file.
  static ControllerConfig load(const std::string& preset_or_file);
  /// The names of the built-in presets.
  static std::vector<std::string> presets();
  /// The text of a built-in preset (its YAML file); throws Error for an unknown name.
  static std::string presetText(const std::string& name);
  /// From a model's metadata lines: `controller.*` keys, or the older `waypoints`, `tracker`
  /// and `shield` keys (docs/model-format.md); nothing recorded: every part off.
  static ControllerConfig fromMetadata(const std::string& metadata);
};

/// Pointers into a stack that buildStack made (null where a part is off), for a caller that
/// reads or steers a part: the Navigator's diagnostics and odometry heading. Valid while the
/// stack lives.
struct StackParts {
  ModelPolicy* model = nullptr;       ///< the inner policy, when it is a ModelPolicy
  WaypointPolicy* planner = nullptr;  ///< planner (and tracker)
  RecoveryPolicy* recovery = nullptr;
  ScanPolicy* scan = nullptr;
};
/// A layer of the caller's own around the stack built so far (the Navigator's turn toward the
/// goal before it sets off).
using StackLayer = std::function<std::unique_ptr<Policy>(std::unique_ptr<Policy>)>;

/// Builds the stack around `inner` from `config`, the one place it is composed: the action
/// shield on a ModelPolicy (shield), the recovery fallback (recovery, with `dwa` for a DWA
/// fallback), the waypoint steering with its tracker (planner, tracker), then `inside_scan`
/// when given, and the start scan (scan), outermost last. `env` gives the costmap geometry,
/// the robot's radius and period. `parts`, when given, receives pointers to the parts. Returns
/// `inner` itself when nothing is enabled. Throws Error for a bad config or a shield on a
/// policy that is not a ModelPolicy.
std::unique_ptr<Policy> buildStack(std::unique_ptr<Policy> inner, const ControllerConfig& config,
                                   const perception::SensingConfig& env, const DwaConfig& dwa,
                                   StackParts* parts = nullptr, const StackLayer& inside_scan = {});

}  // namespace drqn::nav
