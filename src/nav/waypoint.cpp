#include "drqn/nav/waypoint.hpp"

#include "drqn/costmap/costmap.hpp"
#include "drqn/nav/policy.hpp"
#include "drqn/sim/robot.hpp"

#include "drqn/nav/keys.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

namespace drqn::nav {
namespace {

constexpr std::uint8_t kUnknown = 128;
constexpr std::uint8_t kObstacle = 255;
constexpr double kPi = 3.14159265358979323846;

}  // namespace

void WaypointConfig::validate() const {
  auto check = [](const char* field, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "waypoint config: " << field << " = " << v << " must be in [" << lo << ", " << hi << "]";
      throw Error(os.str());
    }
  };
  check("inflation", inflation_m, 0.0, 2.0);
  check("clearance", clearance_m, 0.0, 2.0);
  check("clearance_cost", clearance_cost, 0.0, 1e3);
  check("unknown_cost", unknown_cost, 0.0, 1e3);
  check("blocked_cost", blocked_cost, 0.0, 1e6);
  check("lookahead", lookahead_m, 0.1, 10.0);
  check("world_size", world_size_m, 1.0, 200.0);
  check("period", period_s, 1e-3, 10.0);
  if (fine && !memory) throw Error("waypoint config: fine needs memory");
  check("start_shadow", start_shadow_m, 0.0, 5.0);
  if (start_shadow_m > 0 && !fine) throw Error("waypoint config: start_shadow needs fine");
  check("unknown_edge", unknown_edge_m, 0.0, 1.0);
  if (unknown_edge_m > 0 && !memory) throw Error("waypoint config: unknown_edge needs memory");
}

WaypointConfig WaypointConfig::fromYaml(const YAML::Node& node) { return keys::readAs<Error, WaypointConfig>(node, "waypoints"); }

void TrackerConfig::validate() const {
  auto check = [](const char* field, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "tracker config: " << field << " = " << v << " must be in [" << lo << ", " << hi << "]";
      throw Error(os.str());
    }
  };
  check("clearance", clearance_m, 0.0, 5.0);
  check("horizon", horizon_m, 0.0, 10.0);
  check("lookahead", lookahead_m, 0.05, 5.0);
  check("turn", turn_deg, 0.0, 180.0);
  bool in_table = false;
  for (std::size_t i = 1; i < sim::kLinearVelocities.size(); ++i) in_table |= speed_mps == sim::kLinearVelocities[i];
  if (!in_table) {
    std::ostringstream os;
    os << "tracker config: speed = " << speed_mps << " must be one of 0.2, 0.4, 0.6";
    throw Error(os.str());
  }
}

TrackerConfig TrackerConfig::fromYaml(const YAML::Node& node) { return keys::readAs<Error, TrackerConfig>(node, "tracker"); }

std::string waypointMetadata(const WaypointConfig& c) {
  if (!c.enabled) return "";
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "waypoints=1\nwaypoints.memory=%d\nwaypoints.inflation=%.17g\nwaypoints.clearance=%.17g\n"
                "waypoints.clearance_cost=%.17g\nwaypoints.unknown_cost=%.17g\nwaypoints.blocked_cost=%.17g\n"
                "waypoints.lookahead=%.17g\nwaypoints.world_size=%.17g\n",
                c.memory ? 1 : 0, c.inflation_m, c.clearance_m, c.clearance_cost, c.unknown_cost, c.blocked_cost,
                c.lookahead_m, c.world_size_m);
  return buf;
}

std::string trackerMetadata(const TrackerConfig& c) {
  if (!c.enabled) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "tracker=1\ntracker.clearance=%.17g\ntracker.horizon=%.17g\ntracker.lookahead=%.17g\n"
                "tracker.turn=%.17g\ntracker.speed=%.17g\n",
                c.clearance_m, c.horizon_m, c.lookahead_m, c.turn_deg, c.speed_mps);
  return buf;
}

WaypointPlanner::WaypointPlanner(const WaypointConfig& config, int cells, double resolution_m)
    : config_(config), cells_(cells), resolution_m_(resolution_m) {
  config_.validate();
  if (cells < 2 || cells > 4096 || !std::isfinite(resolution_m) || resolution_m <= 0) {
    throw Error("waypoint planner: bad grid of " + std::to_string(cells) + " cells at " +
                std::to_string(resolution_m) + " m");
  }
  const std::size_t n = static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_);
  cell_cost_.assign(n, 0.f);
  dist_.assign(n, 0.0);
  parent_.assign(n, -1);
  near_obstacle_.assign(n, 0);
  const double reach = config_.inflation_m + config_.clearance_m;
  const int k = static_cast<int>(std::ceil(reach / resolution_m_));
  for (int dr = -k; dr <= k; ++dr) {
    for (int dc = -k; dc <= k; ++dc) {
      const double d = resolution_m_ * std::hypot(dr, dc);
      if (d >= reach && !(dr == 0 && dc == 0)) continue;
      float cost;
      if (d < config_.inflation_m || (dr == 0 && dc == 0)) {
        cost = static_cast<float>(config_.blocked_cost);
      } else {
        cost = static_cast<float>(config_.clearance_cost * (1.0 - (d - config_.inflation_m) / config_.clearance_m));
      }
      inflation_.push_back({dr, dc});
      inflation_cost_.push_back(cost);
    }
  }
}

WaypointPlan WaypointPlanner::plan(const std::uint8_t* map, double sx, double sy, double gx, double gy) {
  const int n = cells_;
  const double res = resolution_m_, half = 0.5 * n * res;
  auto cx = [&](int r) { return half - res * (r + 0.5); };
  auto cy = [&](int c) { return half - res * (c + 0.5); };
  auto sz = [](int i) { return static_cast<std::size_t>(i); };

  // Extra cost per metre of each cell: inflation around obstacles (the largest term), UNKNOWN.
  std::fill(cell_cost_.begin(), cell_cost_.end(), 0.f);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      if (map[r * n + c] != kObstacle) continue;
      for (std::size_t i = 0; i < inflation_.size(); ++i) {
        const int rr = r + inflation_[i][0], cc = c + inflation_[i][1];
        if (rr < 0 || cc < 0 || rr >= n || cc >= n) continue;
        float& v = cell_cost_[sz(rr * n + cc)];
        v = std::max(v, inflation_cost_[i]);
      }
    }
  }
  for (int i = 0; i < n * n; ++i) {
    near_obstacle_[sz(i)] = cell_cost_[sz(i)] > 0.f;
    if (map[i] == kUnknown) cell_cost_[sz(i)] += static_cast<float>(config_.unknown_cost);
  }

  int gr = 0, gc = 0;
  const bool goal_inside = cellOf(gx, gy, gr, gc);
  const int goal_cell = goal_inside ? gr * n + gc : -1;
  int sr = 0, sc = 0;
  if (!cellOf(sx, sy, sr, sc)) {
    sr = std::clamp(sr, 0, n - 1);
    sc = std::clamp(sc, 0, n - 1);
  }

  // A* (the straight-line distance to the goal is a lower bound: every metre costs >= 1), from
  // the start's cell and its neighbours; Dijkstra when the goal lies outside the grid.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::fill(dist_.begin(), dist_.end(), kInf);
  std::fill(parent_.begin(), parent_.end(), -1);
  auto h = [&](int i) { return goal_inside ? std::hypot(cx(i / n) - gx, cy(i % n) - gy) : 0.0; };
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (int r = std::max(0, sr - 1); r <= std::min(n - 1, sr + 1); ++r) {
    for (int c = std::max(0, sc - 1); c <= std::min(n - 1, sc + 1); ++c) {
      const int i = r * n + c;
      dist_[sz(i)] = std::hypot(cx(r) - sx, cy(c) - sy);
      open.push({dist_[sz(i)] + h(i), i});
    }
  }
  static const int kDr[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
  static const int kDc[8] = {0, 0, -1, 1, -1, 1, -1, 1};
  const double diag = res * std::sqrt(2.0);
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    const double d = dist_[sz(i)];
    if (f > d + h(i) + 1e-9) continue;
    if (i == goal_cell) break;
    const int r = i / n, c = i % n;
    for (int k = 0; k < 8; ++k) {
      const int rr = r + kDr[k], cc = c + kDc[k];
      if (rr < 0 || cc < 0 || rr >= n || cc >= n) continue;
      const int j = rr * n + cc;
      const double step = (k < 4 ? res : diag) * (1.0 + 0.5 * (cell_cost_[sz(i)] + cell_cost_[sz(j)]));
      if (d + step < dist_[sz(j)]) {
        dist_[sz(j)] = d + step;
        parent_[sz(j)] = i;
        open.push({d + step + h(j), j});
      }
    }
  }

  // The end cell: the goal's, or the border cell with the least cost to the goal beyond it.
  int end = goal_cell;
  double end_cost = goal_inside ? dist_[sz(goal_cell)] : kInf;
  if (!goal_inside) {
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        if (r != 0 && c != 0 && r != n - 1 && c != n - 1) continue;
        const int i = r * n + c;
        const double total = dist_[sz(i)] + std::hypot(cx(r) - gx, cy(c) - gy);
        if (total < end_cost) {
          end_cost = total;
          end = i;
        }
      }
    }
  }

  WaypointPlan plan;
  plan.cost = end_cost;
  for (int i = end; i >= 0; i = parent_[sz(i)]) plan.path.push_back({cx(i / n), cy(i % n)});
  std::reverse(plan.path.begin(), plan.path.end());
  // A goal in plain sight: the straight line to it (within the grid) keeps out of every band.
  const double span = std::hypot(gx - sx, gy - sy);
  const int samples = static_cast<int>(std::ceil(span / (0.5 * res)));
  bool clear = true;
  for (int k = 0; k <= samples && clear; ++k) {
    const double t = samples > 0 ? static_cast<double>(k) / samples : 0.0;
    int r = 0, c = 0;
    if (cellOf(sx + t * (gx - sx), sy + t * (gy - sy), r, c)) clear = !near_obstacle_[sz(r * n + c)];
  }
  if (clear) {
    plan.x_m = gx;
    plan.y_m = gy;
    plan.goal_reached = true;
    plan.path_length_m = span;
    return plan;
  }
  // The polyline start -> cell centres -> goal; the waypoint lies lookahead_m along it.
  std::vector<std::array<double, 2>> line;
  line.push_back({sx, sy});
  line.insert(line.end(), plan.path.begin(), plan.path.end());
  line.push_back({gx, gy});
  double walked = 0.0;
  bool placed = false;
  for (std::size_t k = 1; k < line.size(); ++k) {
    const double seg = std::hypot(line[k][0] - line[k - 1][0], line[k][1] - line[k - 1][1]);
    if (!placed && seg > 0 && walked + seg >= config_.lookahead_m) {
      const double t = (config_.lookahead_m - walked) / seg;
      plan.x_m = line[k - 1][0] + t * (line[k][0] - line[k - 1][0]);
      plan.y_m = line[k - 1][1] + t * (line[k][1] - line[k - 1][1]);
      placed = true;
    }
    walked += seg;
  }
  plan.path_length_m = walked;
  if (!placed) {
    plan.x_m = gx;
    plan.y_m = gy;
    plan.goal_reached = true;
  }
  return plan;
}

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

const std::uint8_t* newestMap(const sim::Observation& observation, int cells) {
  const std::size_t hw = static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells);
  if (observation.maps.size() < hw || observation.maps.size() % hw != 0) {
    throw Error("waypoints: observation holds " + std::to_string(observation.maps.size()) +
                " map bytes, not a stack of " + std::to_string(cells) + "x" + std::to_string(cells) + " maps");
  }
  return observation.maps.data() + observation.maps.size() - hw;
}

}  // namespace

void WaypointSteering::steer(sim::Observation& observation) {
  if (config_.fine) return steerFine(observation);
  const std::uint8_t* newest = newestMap(observation, local_cells_);
  // The episode map's axes: the first step's heading; then ω·period per step.
  if (started_) heading_ += observation.state[3] * config_.period_s;
  steerAt(observation, newest);
}

void WaypointSteering::steer(sim::Observation& observation, double heading_rad) {
  if (config_.fine) return steerFine(observation);  // the heading is the sensed costmap's
  const std::uint8_t* newest = newestMap(observation, local_cells_);
  heading_ = heading_rad;
  steerAt(observation, newest);
}

void WaypointSteering::steerAt(sim::Observation& observation, const std::uint8_t* newest) {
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

void WaypointSteering::planAndSteer(sim::Observation& observation, double px, double py, double heading,
                                    double gx, double gy) {
  const std::uint8_t* map = plannedMapNow();
  last_ = planner_.plan(map, px, py, gx, gy);
  track(map, px, py, heading, gx, gy);
  if (last_.goal_reached) return;
  const double ch = std::cos(heading), sh = std::sin(heading);
  const double dx = last_.x_m - px, dy = last_.y_m - py;
  observation.state[1] = static_cast<float>(std::atan2(-sh * dx + ch * dy, ch * dx + sh * dy));
}

void WaypointSteering::steerFine(sim::Observation& observation) {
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
  for (std::size_t i = 0; i < sim::kLinearVelocities.size(); ++i)
    if (sim::kLinearVelocities[i] == v) iv = static_cast<int>(i);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sim::kAngularVelocities.size(); ++i) {
    const double err = std::fabs(sim::kAngularVelocities[i] - w);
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
    : inner_(other.inner_->clone()), steering_(other.steering_), tracked_(other.tracked_) {}

void WaypointPolicy::reset() {
  tracked_ = false;
  inner_->reset();
  steering_.reset();
}

int WaypointPolicy::act(const sim::Observation& observation) {
  sim::Observation steered = observation;
  steering_.steer(steered);
  const int action = inner_->act(steered);
  // A stalled tracker is a stall like any other: the inner policy's recovery fallback comes first.
  tracked_ = steering_.trackerAction() >= 0 && !inner_->fallbackActed();
  return tracked_ ? steering_.trackerAction() : action;
}

}  // namespace drqn::nav
