/// @file waypoint.hpp  A grid planner on the local costmap that turns a far goal into a near
/// waypoint along a collision-free path, and a policy wrapper that steers any policy by it
/// (the global-planner / local-controller split of ROS navigation, on the robot's own map).
#pragma once

#include "drqn/costmap/types.hpp"
#include "drqn/perception/perception.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::nav {

/// Parameters of WaypointPlanner and WaypointSteering (docs/waypoints.md; YAML keys in
/// brackets). Off by default: policies then steer toward the goal itself.
struct WaypointConfig {
  bool enabled = false;  ///< [enabled]
  /// Cells whose centre is nearer than this to an OBSTACLE cell's centre are blocked for the
  /// robot's centre (the robot radius plus a margin), m.
  double inflation_m = 0.20;  ///< [inflation]
  /// Beyond inflation_m, a cost that falls linearly to 0 at inflation_m + clearance_m keeps the
  /// path in the middle of passages (ROS's inflation layer), m.
  double clearance_m = 0.30;  ///< [clearance]
  double clearance_cost = 2.0;  ///< [clearance_cost] extra cost per metre at the inflation edge (scaled linearly)
  double unknown_cost = 0.3;    ///< [unknown_cost] extra cost per metre through UNKNOWN cells (0: optimistic)
  /// Crossing a blocked cell costs this per metre instead of being forbidden, so a path
  /// always exists (out of a tight spot, or through a gap the map closed with noise).
  double blocked_cost = 50.0;  ///< [blocked_cost]
  double lookahead_m = 1.0;  ///< [lookahead] arc length along the path to the waypoint, m
  /// Plan on a map of the whole episode (WaypointPolicy): each costmap's known cells are
  /// written into a goal-centred grid of world_size_m, placed by the heading integrated from
  /// the observed angular velocity and the goal's observed position. false: plan on the
  /// newest costmap alone, which forgets what left its 6 m window.
  bool memory = true;           ///< [memory]
  double world_size_m = 20.0;  ///< [world_size] side of the episode map, m
  /// Keep the episode map at the costmap memory's resolution (0.05 m by default) in its
  /// world-aligned frame, its known cells copied one to one from the costmap given to
  /// WaypointSteering::sense() before each step, with the robot's heading and position taken
  /// from the costmap's pose: no resampling. Needs memory; steering then needs sense().
  bool fine = false;  ///< [fine]
  /// The start's shadow (with fine, after a look around on the spot): a bearing from the
  /// episode's start along which no cell between start_shadow_m and start_shadow_m + 1.2 m was
  /// ever seen had its rays stopped nearer than the camera's minimum range, so its UNKNOWN cells
  /// from the robot's radius + 0.05 m out to start_shadow_m are planned as OBSTACLE. The
  /// camera's minimum range, m (0: off).
  double start_shadow_m = 0.0;  ///< [start_shadow]
  /// An obstacle's unseen side: UNKNOWN cells within this distance of an OBSTACLE cell of the
  /// episode map are planned as OBSTACLE (the obstacle is taken to go on where it was not
  /// seen), m (0: off; needs memory).
  double unknown_edge_m = 0.0;  ///< [unknown_edge]
  double period_s = 0.2;       ///< control period, for the heading integration (the robot's), s
  /// Throws Error naming the field out of its domain.
  void validate() const;
  /// Reads the keys above from a map (absent keys keep their defaults); unknown keys and bad
  /// values throw Error naming the key. Validates.
  static WaypointConfig fromYaml(const YAML::Node& node);
  /// The key table (keys.hpp).
  template <class V>
  static void visitKeys(WaypointConfig& c, V& v) {
    v("enabled", c.enabled, "", "steer the policy toward waypoints of the grid planner");
    v("fine", c.fine, "", "episode map at the costmap memory's resolution, copied cell by cell (needs memory)");
    v("inflation", c.inflation_m, "m", "cells nearer than this to an obstacle are blocked");
    v("clearance", c.clearance_m, "m", "band beyond the inflation where a path pays the clearance cost");
    v("clearance_cost", c.clearance_cost, "per m", "extra cost at the inflation's edge, falling to 0 across the band");
    v("unknown_cost", c.unknown_cost, "per m", "extra cost through UNKNOWN cells");
    v("blocked_cost", c.blocked_cost, "per m", "extra cost through a blocked cell");
    v("lookahead", c.lookahead_m, "m", "arc length along the path to the waypoint");
    v("memory", c.memory, "", "plan on a map of the whole episode instead of the newest costmap");
    v("world_size", c.world_size_m, "m", "side of the episode map");
    v("start_shadow", c.start_shadow_m, "m", "the start's unseen near side planned as obstacle out to this (0 off; needs fine)");
    v("unknown_edge", c.unknown_edge_m, "m", "UNKNOWN cells this near an obstacle planned as obstacle (0 off)");
  }
};

/// The keys of an enabled WaypointConfig as model metadata lines (empty when off).
std::string waypointMetadata(const WaypointConfig& config);

/// The result of one plan.
struct WaypointPlan {
  double x_m = 0.0, y_m = 0.0;  ///< the waypoint in the robot frame (x ahead, y left)
  double path_length_m = 0.0;   ///< length of the path to the goal (through the map's border and
                                ///< then straight on when the goal lies outside the map)
  double cost = 0.0;            ///< the path's cost on the grid (to the end cell, plus the
                                ///< straight-line rest beyond the border)
  /// The waypoint is the goal itself: it lies within lookahead_m along the path, or the
  /// straight line to it keeps out of every obstacle's inflation and clearance bands.
  bool goal_reached = false;
  std::vector<std::array<double, 2>> path;  ///< cell centres from the robot to the goal (or the border)
};

/// A* over an 8-connected square grid in the costmap's encoding and orientation (DESIGN.md:
/// cell (r, c) has its centre at x = S/2 − res·(r + ½), y = S/2 − res·(c + ½) for a side S)
/// from a start point to a goal point. A goal outside the grid is reached through a border
/// cell at the straight-line distance from it (the unseen world counts as free). FOOTPRINT
/// and FREE cells cost their length, UNKNOWN cells unknown_cost more per metre, OBSTACLE
/// cells and those within inflation_m of one blocked_cost more, those within the clearance
/// band the linearly falling clearance cost more (the largest obstacle term counts, then
/// UNKNOWN's is added). A step between neighbouring cells i, j costs its length times
/// 1 + (extra_i + extra_j)/2. Deterministic.
class WaypointPlanner {
 public:
  /// A grid of cells x cells at resolution_m. Throws Error for a bad config or grid.
  WaypointPlanner(const WaypointConfig& config, int cells, double resolution_m);
  /// Plans on `map` (cells² uint8, row-major) from (start_x, start_y) to (goal_x, goal_y), all
  /// in the grid's frame; the plan's waypoint and path are in that frame too.
  WaypointPlan plan(const std::uint8_t* map, double start_x, double start_y, double goal_x, double goal_y);
  const WaypointConfig& config() const { return config_; }
  int cells() const { return cells_; }
  double resolution() const { return resolution_m_; }
  /// The cell (row from +x, column from +y) holding grid-frame point (x, y); false (with the
  /// unclamped indices) when it lies outside the grid.
  bool cellOf(double x, double y, int& row, int& col) const {
    const double half = 0.5 * cells_ * resolution_m_;
    row = static_cast<int>(std::floor((half - x) / resolution_m_));
    col = static_cast<int>(std::floor((half - y) / resolution_m_));
    return row >= 0 && col >= 0 && row < cells_ && col < cells_;
  }

 private:
  WaypointConfig config_;
  int cells_ = 60;
  double resolution_m_ = 0.1;
  std::vector<float> cell_cost_;  // extra cost per metre of each cell
  std::vector<std::uint8_t> near_obstacle_;  // within an obstacle's bands
  std::vector<double> dist_;
  std::vector<int> parent_;
  std::vector<std::array<int, 2>> inflation_;  // (dr, dc) offsets within the bands, with their costs:
  std::vector<float> inflation_cost_;
};

/// A path tracker for narrow passages (docs/waypoints.md, "Narrow passages"): while the
/// planner's path within horizon_m of the robot runs nearer than clearance_m to an OBSTACLE
/// cell (but not within the planner's inflation, where the map shows no room), the tracker
/// drives instead of the steered policy: it turns in place toward the path point lookahead_m
/// ahead when that point lies more than turn_deg off the heading, else drives at speed_mps on
/// the pure-pursuit arc through it. Off by default. YAML keys in brackets.
struct TrackerConfig {
  bool enabled = false;      ///< [enabled]
  double clearance_m = 0.5;  ///< [clearance] a path point this near an obstacle cell's centre is narrow, m
  double horizon_m = 2.0;    ///< [horizon] arc length of the path checked ahead, m
  double lookahead_m = 0.3;  ///< [lookahead] arc length to the tracked point, m
  double turn_deg = 20.0;    ///< [turn] heading error above which the tracker turns in place, degrees
  double speed_mps = 0.6;    ///< [speed] forward speed, one of the action table's (0.2, 0.4, 0.6), m/s
  /// Throws Error naming the field out of its domain.
  void validate() const;
  /// Reads the keys above (absent keys keep their defaults); unknown keys and bad values throw
  /// Error naming the key. Validates.
  static TrackerConfig fromYaml(const YAML::Node& node);
  /// The key table (keys.hpp).
  template <class V>
  static void visitKeys(TrackerConfig& c, V& v) {
    v("enabled", c.enabled, "", "a path tracker drives through narrow passages of the planner's path");
    v("clearance", c.clearance_m, "m", "a path point this near an obstacle is narrow");
    v("horizon", c.horizon_m, "m", "path length checked ahead");
    v("lookahead", c.lookahead_m, "m", "path length to the tracked point");
    v("turn", c.turn_deg, "deg", "heading error above which the tracker turns in place");
    v("speed", c.speed_mps, "m/s", "forward speed: 0.2, 0.4 or 0.6");
  }
};

/// The keys of an enabled TrackerConfig as model metadata lines (`tracker=1`, `tracker.*`;
/// empty when off).
std::string trackerMetadata(const TrackerConfig& config);

/// Rewrites observations so that their goal bearing is the waypoint's (the distance stays the
/// goal's; maps and velocities are unchanged). With config.memory it keeps the episode map
/// (reset() clears it at an episode's start): the robot's heading θ is the sum of ω·period
/// over the steps, its position follows from the goal's distance and bearing, since the goal
/// stands still (the map's origin). Deterministic; copyable (one per environment).
class WaypointSteering {
 public:
  /// `map`: the costmap geometry of the observations. Throws Error for a bad config.
  WaypointSteering(const WaypointConfig& config, const costmap::CostmapConfig& map);

  void reset();
  /// The costmap the next observation was sensed with (config fine: needed before every
  /// steer(); otherwise ignored). It must outlive that steer() call.
  void sense(const costmap::LocalCostmap& map) { sensed_ = &map; }
  /// Steers `observation` in place (the newest of its maps is planned on, or with fine the
  /// sensed costmap's memory). Throws Error for an observation whose maps do not fit the
  /// costmap, or with fine when no costmap of a fitting geometry was sensed.
  void steer(perception::Observation& observation);
  /// The same with the robot's heading known (a robot's odometry yaw): the episode map's axes are
  /// then those of the heading's frame and nothing is integrated.
  void steer(perception::Observation& observation, double heading_rad);
  const WaypointConfig& config() const { return config_; }
  /// Tracks narrow passages from the next steer() on (TrackerConfig). Throws Error for a bad config.
  void setTracker(const TrackerConfig& tracker);
  const TrackerConfig& tracker() const { return tracker_; }
  /// The tracker's action for the last steered observation, or -1 when the tracker is off or
  /// the path ahead is not narrow.
  int trackerAction() const { return tracker_action_; }
  /// The last plan; with memory its waypoint and path are in the episode map's frame (goal at
  /// the origin, x along the first heading; with fine: the costmap anchor's axes, origin at
  /// the memory-cell corner at or below the goal).
  const WaypointPlan& lastPlan() const { return last_; }
  /// The episode map (memory mode; empty before the first step), costmap encoding, a
  /// planner-sized square grid (at the memory's resolution with fine).
  const std::vector<std::uint8_t>& episodeMap() const { return world_; }
  /// The map the last plan was made on: the episode map, with start_shadow its shadow's cells
  /// and with unknown_edge the unseen cells at obstacles' edges as OBSTACLE.
  const std::vector<std::uint8_t>& plannedMap() const { return editsMap() ? plan_map_ : world_; }

 private:
  void remember(const std::uint8_t* local, double px, double py);
  void steerAt(perception::Observation& observation, const std::uint8_t* newest);
  void steerFine(perception::Observation& observation);
  void planAndSteer(perception::Observation& observation, double px, double py, double heading, double gx, double gy);
  void track(const std::uint8_t* map, double px, double py, double heading, double gx, double gy);
  bool editsMap() const { return config_.start_shadow_m > 0 || config_.unknown_edge_m > 0; }
  const std::uint8_t* plannedMapNow();
  void markStartShadow();
  void markUnknownEdges();

  WaypointConfig config_;
  TrackerConfig tracker_;
  int tracker_action_ = -1;
  std::vector<std::array<double, 2>> track_line_;  // track()'s polyline, reused
  int local_cells_ = 60;
  double resolution_m_ = 0.1;
  WaypointPlanner planner_;
  WaypointPlan last_;
  std::vector<std::uint8_t> world_;
  bool started_ = false;
  double heading_ = 0.0;
  const costmap::LocalCostmap* sensed_ = nullptr;
  // fine: the costmap anchor of the episode map, and its origin as a global memory index.
  costmap::Pose2D anchor_;
  long origin_i_ = 0, origin_j_ = 0;
  double goal_x_ = 0.0, goal_y_ = 0.0;  // the goal in the episode map's frame
  // start_shadow: the start in the episode map's frame, the robot's radius, the planned map.
  double start_x_ = 0.0, start_y_ = 0.0;
  double robot_radius_m_ = 0.25;
  std::vector<std::uint8_t> plan_map_;
  std::vector<std::array<int, 2>> edge_offsets_;  // unknown_edge: cell offsets within its distance
};

}  // namespace drqn::nav
