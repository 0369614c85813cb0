/// @file waypoint.cpp  The waypoint and tracker configs and the A* WaypointPlanner.
#include "drqn/nav/control/waypoint.hpp"
#include "drqn/core/keys.hpp"
#include "drqn/core/math.hpp"
#include "drqn/costmap/costmap.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/robot.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

namespace drqn::nav {
namespace {
constexpr std::uint8_t kUnknown = costmap::UNKNOWN;
constexpr std::uint8_t kObstacle = costmap::OBSTACLE;

// check(field, v, lo, hi) throws Error("<what>: field = v must be in [lo, hi]").
auto rangeCheck(const char* what) {
  return [what](const char* field, double v, double lo, double hi) {
    core::keys::checkRange<Error>(what, field, v, lo, hi);
  };
}
}  // namespace

void WaypointConfig::validate() const {
  const auto check = rangeCheck("waypoint config");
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

WaypointConfig WaypointConfig::fromYaml(const YAML::Node& node) { return core::keys::readAs<Error, WaypointConfig>(node, "waypoints"); }

void TrackerConfig::validate() const {
  const auto check = rangeCheck("tracker config");
  check("clearance", clearance_m, 0.0, 5.0);
  check("horizon", horizon_m, 0.0, 10.0);
  check("lookahead", lookahead_m, 0.05, 5.0);
  check("turn", turn_deg, 0.0, 180.0);
  bool in_table = false;
  for (std::size_t i = 1; i < perception::kLinearVelocities.size(); ++i) in_table |= speed_mps == perception::kLinearVelocities[i];
  if (!in_table) {
    std::ostringstream os;
    os << "tracker config: speed = " << speed_mps << " must be one of 0.2, 0.4, 0.6";
    throw Error(os.str());
  }
}

TrackerConfig TrackerConfig::fromYaml(const YAML::Node& node) { return core::keys::readAs<Error, TrackerConfig>(node, "tracker"); }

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

}  // namespace drqn::nav
