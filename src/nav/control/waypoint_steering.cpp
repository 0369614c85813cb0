/// @file waypoint_steering.cpp  WaypointSteering (the episode map, the planned map's edits, the
/// passage tracker) and the WaypointPolicy wrapper.
#include "drqn/core/math.hpp"
#include "drqn/costmap/costmap.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/nav/control/waypoint.hpp"
#include "drqn/perception/robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace drqn::nav {
namespace {

constexpr std::uint8_t kUnknown = costmap::UNKNOWN;
constexpr std::uint8_t kObstacle = costmap::OBSTACLE;
using core::kPi;

}  // namespace

namespace {

// The planner's grid: the costmap's image, the episode map at the image's resolution, or
// (fine) at the memory's.
double plannerResolution(const WaypointConfig& config, const costmap::CostmapConfig& map) {
  return config.fine ? map.resolution_m / map.memory_subdivision : map.resolution_m;
}

int worldCells(const WaypointConfig& config, const costmap::CostmapConfig& map) {
  config.validate();
  map.validate();
  if (!config.memory) return map.cells();
  const int n = static_cast<int>(std::lround(config.world_size_m / plannerResolution(config, map)));
  return config.fine ? n + n % 2 : n;  // fine: even, so that the grid's centre is a cell corner
}

}  // namespace

WaypointSteering::WaypointSteering(const WaypointConfig& config, const costmap::CostmapConfig& map)
    : config_(config),
      local_cells_(map.cells()),
      resolution_m_(map.resolution_m),
      planner_(config, worldCells(config, map), plannerResolution(config, map)),
      robot_radius_m_(map.robot_radius_m) {
  // unknown_edge: the cell offsets within its distance.
  const int k = static_cast<int>(std::floor(config_.unknown_edge_m / planner_.resolution()));
  for (int dr = -k; dr <= k; ++dr)
    for (int dc = -k; dc <= k; ++dc)
      if ((dr || dc) && planner_.resolution() * std::hypot(dr, dc) <= config_.unknown_edge_m)
        edge_offsets_.push_back({dr, dc});
}

void WaypointSteering::setTracker(const TrackerConfig& tracker) {
  tracker.validate();
  tracker_ = tracker;
}

void WaypointSteering::reset() {
  tracker_action_ = -1;
  started_ = false;
  heading_ = 0.0;
  world_.clear();
  last_ = {};
  sensed_ = nullptr;
}

void WaypointSteering::remember(const std::uint8_t* local, double px, double py) {
  const int n = planner_.cells(), m = local_cells_;
  const double res = resolution_m_, half_w = 0.5 * n * res, half_l = 0.5 * m * res;
  const double ch = std::cos(heading_), sh = std::sin(heading_);
  // FREE first, then OBSTACLE, so that an obstacle cell is never lost to a free neighbour that
  // lands on the same episode-map cell.
  for (const std::uint8_t value : {std::uint8_t{0}, kObstacle}) {
    for (int r = 0; r < m; ++r) {
      const double x = half_l - res * (r + 0.5);
      for (int c = 0; c < m; ++c) {
        if (local[r * m + c] != value) continue;
        const double y = half_l - res * (c + 0.5);
        const double wx = px + ch * x - sh * y, wy = py + sh * x + ch * y;
        const int wr = static_cast<int>(std::floor((half_w - wx) / res));
        const int wc = static_cast<int>(std::floor((half_w - wy) / res));
        if (wr < 0 || wc < 0 || wr >= n || wc >= n) continue;
        world_[static_cast<std::size_t>(wr * n + wc)] = value;
      }
    }
  }
}

namespace {

const std::uint8_t* newestMap(const perception::Observation& observation, int cells) {
  const std::size_t hw = static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells);
  if (observation.maps.size() < hw || observation.maps.size() % hw != 0) {
    throw Error("waypoints: observation holds " + std::to_string(observation.maps.size()) +
                " map bytes, not a stack of " + std::to_string(cells) + "x" + std::to_string(cells) + " maps");
  }
  return observation.maps.data() + observation.maps.size() - hw;
}

}  // namespace

void WaypointSteering::steer(perception::Observation& observation) {
  if (config_.fine) return steerFine(observation);
  const std::uint8_t* newest = newestMap(observation, local_cells_);
  // The episode map's axes: the first step's heading; then ω·period per step.
  if (started_) heading_ += observation.state[3] * config_.period_s;
  steerAt(observation, newest);
}

void WaypointSteering::steer(perception::Observation& observation, double heading_rad) {
  if (config_.fine) return steerFine(observation);  // the heading is the sensed costmap's
  const std::uint8_t* newest = newestMap(observation, local_cells_);
  heading_ = heading_rad;
  steerAt(observation, newest);
}

void WaypointSteering::steerAt(perception::Observation& observation, const std::uint8_t* newest) {
  const double d = observation.state[0], b = observation.state[1];
  if (!config_.memory) {
    const double gx = d * std::cos(b), gy = d * std::sin(b);
    last_ = planner_.plan(newest, 0.0, 0.0, gx, gy);
    track(newest, 0.0, 0.0, 0.0, gx, gy);
    if (!last_.goal_reached) observation.state[1] = static_cast<float>(std::atan2(last_.y_m, last_.x_m));
    return;
  }
  // The goal at the origin; the robot where the goal's distance and bearing place it.
  if (!started_) world_.assign(static_cast<std::size_t>(planner_.cells()) * planner_.cells(), kUnknown);
  started_ = true;
  const double ch = std::cos(heading_), sh = std::sin(heading_);
  const double gx_r = d * std::cos(b), gy_r = d * std::sin(b);
  const double px = -(ch * gx_r - sh * gy_r), py = -(sh * gx_r + ch * gy_r);
  remember(newest, px, py);
  planAndSteer(observation, px, py, heading_, 0.0, 0.0);
}

const std::uint8_t* WaypointSteering::plannedMapNow() {
  if (!editsMap()) return world_.data();
  plan_map_ = world_;
  if (config_.start_shadow_m > 0) markStartShadow();
  if (config_.unknown_edge_m > 0) markUnknownEdges();
  return plan_map_.data();
}

void WaypointSteering::markUnknownEdges() {
  const int n = planner_.cells();
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      if (world_[static_cast<std::size_t>(r) * n + c] != kObstacle) continue;
      for (const auto& o : edge_offsets_) {
        const int rr = r + o[0], cc = c + o[1];
        if (rr < 0 || cc < 0 || rr >= n || cc >= n) continue;
        const std::size_t i = static_cast<std::size_t>(rr) * n + cc;
        if (world_[i] == kUnknown) plan_map_[i] = kObstacle;
      }
    }
  }
}

void WaypointSteering::markStartShadow() {
  const std::size_t n = static_cast<std::size_t>(planner_.cells());
  auto index = [&](double x, double y) -> long {
    int r = 0, c = 0;
    return planner_.cellOf(x, y, r, c) ? static_cast<long>(static_cast<std::size_t>(r) * n + static_cast<std::size_t>(c)) : -1;
  };
  const double blind = config_.start_shadow_m, far = blind + 1.2, near = robot_radius_m_ + 0.05;
  const double step = 0.5 * planner_.resolution();
  constexpr int kRays = 360;
  for (int k = 0; k < kRays; ++k) {
    const double th = 2.0 * kPi * k / kRays, ux = std::cos(th), uy = std::sin(th);
    bool seen = false;
    for (double r = blind; r <= far && !seen; r += step) {
      const long i = index(start_x_ + r * ux, start_y_ + r * uy);
      seen = i >= 0 && world_[static_cast<std::size_t>(i)] != kUnknown;
    }
    if (seen) continue;
    for (double r = near; r < blind; r += step) {
      const long i = index(start_x_ + r * ux, start_y_ + r * uy);
      if (i >= 0 && plan_map_[static_cast<std::size_t>(i)] == kUnknown) plan_map_[static_cast<std::size_t>(i)] = kObstacle;
    }
  }
}

void WaypointSteering::planAndSteer(perception::Observation& observation, double px, double py, double heading,
                                    double gx, double gy) {
  const std::uint8_t* map = plannedMapNow();
  last_ = planner_.plan(map, px, py, gx, gy);
  track(map, px, py, heading, gx, gy);
  if (last_.goal_reached) return;
  const double ch = std::cos(heading), sh = std::sin(heading);
  const double dx = last_.x_m - px, dy = last_.y_m - py;
  observation.state[1] = static_cast<float>(std::atan2(-sh * dx + ch * dy, ch * dx + sh * dy));
}

void WaypointSteering::steerFine(perception::Observation& observation) {
  const costmap::LocalCostmap* map = sensed_;
  sensed_ = nullptr;
  if (map == nullptr || !map->hasPose()) throw Error("waypoints: fine needs the costmap of each observation (sense())");
  const costmap::LocalCostmap::Memory mem = map->memory();
  if (std::fabs(mem.resolution_m - planner_.resolution()) > 1e-12 * planner_.resolution()) {
    throw Error("waypoints: the sensed costmap's memory is at " + std::to_string(mem.resolution_m) +
                " m, the planner's grid at " + std::to_string(planner_.resolution()) + " m");
  }
  const double res = mem.resolution_m;
  const int n = planner_.cells();
  // The robot in the anchor frame.
  const costmap::Pose2D pose = map->pose();
  const double ca = std::cos(mem.anchor.yaw_rad), sa = std::sin(mem.anchor.yaw_rad);
  const double dx = pose.x_m - mem.anchor.x_m, dy = pose.y_m - mem.anchor.y_m;
  const double ax = ca * dx + sa * dy, ay = -sa * dx + ca * dy;
  const double heading = pose.yaw_rad - mem.anchor.yaw_rad;
  const bool same_anchor = mem.anchor.x_m == anchor_.x_m && mem.anchor.y_m == anchor_.y_m &&
                           mem.anchor.yaw_rad == anchor_.yaw_rad;
  if (!started_ || !same_anchor) {
    // The goal (standing still) from its distance and bearing; the map's origin is the memory
    // cell corner at or below it, so that memory cells land on episode cells one to one.
    const double d = observation.state[0], b = observation.state[1];
    const double gx = ax + d * std::cos(heading + b), gy = ay + d * std::sin(heading + b);
    origin_i_ = static_cast<long>(std::floor(gx / res));
    origin_j_ = static_cast<long>(std::floor(gy / res));
    goal_x_ = gx - origin_i_ * res;
    goal_y_ = gy - origin_j_ * res;
    anchor_ = mem.anchor;
    world_.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), kUnknown);
    start_x_ = ax - origin_i_ * res;
    start_y_ = ay - origin_j_ * res;
    started_ = true;
  }
  // Known memory cells, one to one: global index I = origin_i + n/2 - 1 - row (the planner's
  // rows run from +x to -x), likewise for columns.
  const long top = origin_i_ + n / 2 - 1, left = origin_j_ + n / 2 - 1;
  for (int i = 0; i < mem.size; ++i) {
    const long r = top - (mem.origin_i + i);
    if (r < 0 || r >= n) continue;
    const std::uint8_t* row = mem.cells + static_cast<std::size_t>(i) * static_cast<std::size_t>(mem.size);
    for (int j = 0; j < mem.size; ++j) {
      if (row[j] == kUnknown) continue;
      const long c = left - (mem.origin_j + j);
      if (c < 0 || c >= n) continue;
      world_[static_cast<std::size_t>(r * n + c)] = row[j];
    }
  }
  planAndSteer(observation, ax - origin_i_ * res, ay - origin_j_ * res, heading, goal_x_, goal_y_);
}

void WaypointSteering::track(const std::uint8_t* map, double px, double py, double heading, double gx,
                             double gy) {
  tracker_action_ = -1;
  if (!tracker_.enabled) return;
  const int n = planner_.cells();
  const double res = planner_.resolution(), half = 0.5 * n * res;
  // The polyline robot -> path cell centres -> goal (a buffer kept across steps).
  std::vector<std::array<double, 2>>& line = track_line_;
  line.clear();
  line.push_back({px, py});
  line.insert(line.end(), last_.path.begin(), last_.path.end());
  line.push_back({gx, gy});
  // Nearest OBSTACLE cell centre within clearance_m of a point (brute force over a window).
  const int reach = static_cast<int>(std::ceil(tracker_.clearance_m / res));
  auto clearance = [&](double x, double y) {
    const int r0 = static_cast<int>(std::floor((half - x) / res)), c0 = static_cast<int>(std::floor((half - y) / res));
    double best = std::numeric_limits<double>::infinity();
    for (int r = std::max(0, r0 - reach); r <= std::min(n - 1, r0 + reach); ++r) {
      for (int c = std::max(0, c0 - reach); c <= std::min(n - 1, c0 + reach); ++c) {
        if (map[r * n + c] != kObstacle) continue;
        best = std::min(best, std::hypot(half - res * (r + 0.5) - x, half - res * (c + 0.5) - y));
      }
    }
    return best;
  };
  // Walk the polyline: the narrowest point within the horizon, and the tracked point.
  double narrowest = std::numeric_limits<double>::infinity(), walked = 0.0;
  double tx = gx, ty = gy;
  bool placed = false;
  const double step = 0.5 * res;
  for (std::size_t k = 1; k < line.size() && (walked <= tracker_.horizon_m || !placed); ++k) {
    const double ax = line[k - 1][0], ay = line[k - 1][1];
    const double seg = std::hypot(line[k][0] - ax, line[k][1] - ay);
    if (seg <= 0) continue;
    const int samples = std::max(1, static_cast<int>(std::ceil(seg / step)));
    for (int s = 1; s <= samples; ++s) {
      const double t = static_cast<double>(s) / samples, at = walked + t * seg;
      const double x = ax + t * (line[k][0] - ax), y = ay + t * (line[k][1] - ay);
      if (at <= tracker_.horizon_m) narrowest = std::min(narrowest, clearance(x, y));
      if (!placed && at >= tracker_.lookahead_m) tx = x, ty = y, placed = true;
    }
    walked += seg;
  }
  if (!(narrowest < tracker_.clearance_m) || narrowest < config_.inflation_m) return;
  // The tracked point in the robot frame (x ahead, y left).
  const double ch = std::cos(heading), sh = std::sin(heading), dx = tx - px, dy = ty - py;
  const double fx = ch * dx + sh * dy, fy = -sh * dx + ch * dy;
  const double bearing = std::atan2(fy, fx), dist = std::hypot(fx, fy);
  double v = 0.0, w = std::clamp(bearing, -0.9, 0.9);
  if (std::fabs(bearing) <= tracker_.turn_deg * kPi / 180.0) {
    v = tracker_.speed_mps;
    w = dist > 1e-9 ? 2.0 * v * std::sin(bearing) / dist : 0.0;
  }
  int iv = 0, iw = 0;
  for (std::size_t i = 0; i < perception::kLinearVelocities.size(); ++i)
    if (perception::kLinearVelocities[i] == v) iv = static_cast<int>(i);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < perception::kAngularVelocities.size(); ++i) {
    const double err = std::fabs(perception::kAngularVelocities[i] - w);
    if (err < best - 1e-12) best = err, iw = static_cast<int>(i);
  }
  tracker_action_ = 7 * iv + iw;
}

WaypointPolicy::WaypointPolicy(std::unique_ptr<Policy> inner, const WaypointConfig& config,
                               const costmap::CostmapConfig& map)
    : inner_(std::move(inner)), steering_(config, map) {
  if (!inner_) throw Error("waypoint policy: no inner policy");
}

WaypointPolicy::WaypointPolicy(const WaypointPolicy& other)
    : inner_(other.inner_->clone()), steering_(other.steering_), tracked_(other.tracked_), heading_(other.heading_) {}

void WaypointPolicy::reset() {
  tracked_ = false;
  heading_.reset();
  inner_->reset();
  steering_.reset();
}

int WaypointPolicy::act(const perception::Observation& observation) {
  perception::Observation steered = observation;
  if (heading_) {
    steering_.steer(steered, *heading_);
    heading_.reset();
  } else {
    steering_.steer(steered);
  }
  const int action = inner_->act(steered);
  // A stalled tracker is a stall like any other: the inner policy's recovery fallback comes first.
  const Driver inner = inner_->driver();
  tracked_ = steering_.trackerAction() >= 0 && inner != Driver::Fallback && inner != Driver::Tracker;
  return tracked_ ? steering_.trackerAction() : action;
}

}  // namespace drqn::nav
