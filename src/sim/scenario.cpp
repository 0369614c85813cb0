/// @file scenario.cpp  Obstacle expansion, validation, solvability and the random family's config.
#include "drqn/sim/scenario.hpp"
#include "drqn/core/math.hpp"
#include "scenario_detail.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

namespace drqn::sim {

namespace {
using core::kPi;
using detail::kDeg;

// Fixed furniture proportions (docs/scenario-format.md).
constexpr double kDeskTop = 0.03, kDeskLeg = 0.05, kDeskInset = 0.03;
constexpr double kTableTop = 0.03, kTableFoot = 0.04;
constexpr double kChairSeat = 0.05, kChairFoot = 0.03;
constexpr double kShelfSlab = 0.04, kShelfPanel = 0.04;

Primitive box(double x, double y, double yaw, double hx, double hy, double z0, double z1, int idx) {
  Primitive p;
  p.shape = Primitive::Shape::Box;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  p.half_x_m = hx;
  p.half_y_m = hy;
  p.z_min_m = z0;
  p.z_max_m = z1;
  p.obstacle = idx;
  return p;
}
Primitive cyl(double x, double y, double r, double z0, double z1, int idx) {
  Primitive p;
  p.shape = Primitive::Shape::Cylinder;
  p.x_m = x;
  p.y_m = y;
  p.half_x_m = r;
  p.half_y_m = r;
  p.z_min_m = z0;
  p.z_max_m = z1;
  p.obstacle = idx;
  return p;
}


std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw Error("field '" + field + "': " + why);
}

void positive(double v, const std::string& field) {
  if (!std::isfinite(v)) fail(field, "not finite (value " + num(v) + ")");
  if (v <= 0.0) fail(field, (v < 0.0 ? "negative" : "zero") + std::string(" (value ") + num(v) + ")");
}
void finite(double v, const std::string& field) {
  if (!std::isfinite(v)) fail(field, "not finite (value " + num(v) + ")");
}

// Smallest footprint distance from (x, y) to primitives that overlap the robot's height.
double planarClearance(const std::vector<Primitive>& prims, double x, double y, double height) {
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& p : prims) {
    if (p.z_min_m >= height || p.z_max_m <= 0.0) continue;
    best = std::min(best, p.footprintDistance(x, y));
  }
  return best;
}

}  // namespace

const char* toString(ObstacleType type) {
  switch (type) {
    case ObstacleType::Box: return "box";
    case ObstacleType::Cylinder: return "cylinder";
    case ObstacleType::Step: return "step";
    case ObstacleType::Desk: return "desk";
    case ObstacleType::RoundTable: return "round_table";
    case ObstacleType::RoundChair: return "round_chair";
    case ObstacleType::Shelf: return "shelf";
  }
  return "?";
}

bool ObstacleSpec::is3d() const {
  switch (type) {
    case ObstacleType::Box:
    case ObstacleType::Cylinder:
      return z_m > 0.0;
    default:
      return true;
  }
}

Pose2D Scenario::startPose() const { return {start_x_m, start_y_m, start_yaw_deg * kDeg}; }
double Scenario::startGoalDistance() const {
  return std::hypot(goal_x_m - start_x_m, goal_y_m - start_y_m);
}

std::vector<Primitive> primitivesOf(const ObstacleSpec& o, int index) {
  std::vector<Primitive> out;
  const double yaw = o.yaw_deg * kDeg;
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto local = [&](double lx, double ly, double& wx, double& wy) {
    wx = o.x_m + c * lx - s * ly;
    wy = o.y_m + s * lx + c * ly;
  };
  const double hx = 0.5 * o.size_x_m, hy = 0.5 * o.size_y_m;
  switch (o.type) {
    case ObstacleType::Box:
      out.push_back(box(o.x_m, o.y_m, yaw, hx, hy, o.z_m, o.z_m + o.height_m, index));
      break;
    case ObstacleType::Step:
      out.push_back(box(o.x_m, o.y_m, yaw, hx, hy, 0.0, o.height_m, index));
      break;
    case ObstacleType::Cylinder:
      out.push_back(cyl(o.x_m, o.y_m, o.radius_m, o.z_m, o.z_m + o.height_m, index));
      break;
    case ObstacleType::Desk: {
      out.push_back(box(o.x_m, o.y_m, yaw, hx, hy, o.height_m - kDeskTop, o.height_m, index));
      const double lx = hx - kDeskInset - 0.5 * kDeskLeg, ly = hy - kDeskInset - 0.5 * kDeskLeg;
      for (int k = 0; k < 4; ++k) {
        double wx, wy;
        local((k & 1) ? lx : -lx, (k & 2) ? ly : -ly, wx, wy);
        out.push_back(box(wx, wy, yaw, 0.5 * kDeskLeg, 0.5 * kDeskLeg, 0.0, o.height_m - kDeskTop, index));
      }
      break;
    }
    case ObstacleType::RoundTable:
      out.push_back(cyl(o.x_m, o.y_m, o.radius_m, o.height_m - kTableTop, o.height_m, index));
      out.push_back(cyl(o.x_m, o.y_m, kTableFoot, 0.0, o.height_m - kTableTop, index));
      break;
    case ObstacleType::RoundChair:
      out.push_back(cyl(o.x_m, o.y_m, o.radius_m, o.height_m - kChairSeat, o.height_m, index));
      out.push_back(cyl(o.x_m, o.y_m, kChairFoot, 0.0, o.height_m - kChairSeat, index));
      break;
    case ObstacleType::Shelf: {
      out.push_back(box(o.x_m, o.y_m, yaw, hx, hy, o.height_m - kShelfSlab, o.height_m, index));
      double wx, wy;
      local(0.0, -hy + 0.5 * kShelfPanel, wx, wy);
      out.push_back(box(wx, wy, yaw, hx, 0.5 * kShelfPanel, 0.0, o.height_m - kShelfSlab, index));
      break;
    }
  }
  return out;
}

std::vector<Primitive> wallsOf(const ArenaSpec& a) {
  const double X = 0.5 * a.size_x_m, Y = 0.5 * a.size_y_m, t = a.wall_thickness_m, h = a.wall_height_m;
  return {box(0.0, Y + 0.5 * t, 0.0, X + t, 0.5 * t, 0.0, h, -1),
          box(0.0, -Y - 0.5 * t, 0.0, X + t, 0.5 * t, 0.0, h, -1),
          box(X + 0.5 * t, 0.0, 0.0, 0.5 * t, Y, 0.0, h, -1),
          box(-X - 0.5 * t, 0.0, 0.0, 0.5 * t, Y, 0.0, h, -1)};
}

void validateGeometry(const Scenario& s) {
  positive(s.arena.size_x_m, "arena.size");
  positive(s.arena.size_y_m, "arena.size");
  positive(s.arena.wall_height_m, "arena.wall_height");
  positive(s.arena.wall_thickness_m, "arena.wall_thickness");
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const ObstacleSpec& o = s.obstacles[i];
    const std::string f = "obstacles[" + std::to_string(i) + "].";
    finite(o.x_m, f + "center");
    finite(o.y_m, f + "center");
    finite(o.yaw_deg, f + "yaw_deg");
    switch (o.type) {
      case ObstacleType::Box:
      case ObstacleType::Step:
      case ObstacleType::Desk:
      case ObstacleType::Shelf:
        positive(o.size_x_m, f + "size");
        positive(o.size_y_m, f + "size");
        break;
      default:
        positive(o.radius_m, f + "radius");
    }
    positive(o.height_m, f + "height");
    finite(o.z_m, f + "z");
    if (o.z_m < 0.0) fail(f + "z", "negative (value " + num(o.z_m) + ")");
    if (o.type == ObstacleType::Desk) {
      if (o.size_x_m <= 2.0 * (kDeskInset + kDeskLeg) || o.size_y_m <= 2.0 * (kDeskInset + kDeskLeg))
        fail(f + "size", "desk smaller than its legs (" + num(o.size_x_m) + " x " + num(o.size_y_m) + ")");
      if (o.height_m <= kDeskTop) fail(f + "height", "desk lower than its top (" + num(o.height_m) + ")");
    }
    if (o.type == ObstacleType::RoundTable && (o.height_m <= kTableTop || o.radius_m <= kTableFoot))
      fail(f + "radius", "table too small (radius " + num(o.radius_m) + ", height " + num(o.height_m) + ")");
    if (o.type == ObstacleType::RoundChair && (o.height_m <= kChairSeat || o.radius_m <= kChairFoot))
      fail(f + "radius", "chair too small (radius " + num(o.radius_m) + ", height " + num(o.height_m) + ")");
    if (o.type == ObstacleType::Shelf && (o.height_m <= kShelfSlab || o.size_y_m <= kShelfPanel))
      fail(f + "size", "shelf too small");
    finite(o.motion.speed_mps, f + "motion.speed");
    if (o.motion.speed_mps < 0.0) fail(f + "motion.speed", "negative (value " + num(o.motion.speed_mps) + ")");
    for (const auto& w : o.motion.waypoints) {
      finite(w[0], f + "motion.waypoints");
      finite(w[1], f + "motion.waypoints");
    }
  }
}

void validate(const Scenario& s, const RobotBody& body) {
  validateGeometry(s);
  finite(s.start_x_m, "start");
  finite(s.start_y_m, "start");
  finite(s.start_yaw_deg, "start.yaw_deg");
  finite(s.goal_x_m, "goal");
  finite(s.goal_y_m, "goal");
  const double X = 0.5 * s.arena.size_x_m, Y = 0.5 * s.arena.size_y_m;
  auto inside = [&](double x, double y) { return std::abs(x) <= X && std::abs(y) <= Y; };
  if (!inside(s.start_x_m, s.start_y_m))
    fail("start", "outside the arena (" + num(s.start_x_m) + ", " + num(s.start_y_m) + ")");
  if (!inside(s.goal_x_m, s.goal_y_m))
    fail("goal", "outside the arena (" + num(s.goal_x_m) + ", " + num(s.goal_y_m) + ")");
  constexpr double kMaxObstacleSpeed = 5.0;  // m/s: faster than anything that moves indoors
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const MotionSpec& m = s.obstacles[i].motion;
    const std::string f = "obstacles[" + std::to_string(i) + "].";
    if (m.speed_mps > kMaxObstacleSpeed)
      fail(f + "motion.speed", "faster than " + num(kMaxObstacleSpeed) + " m/s (value " + num(m.speed_mps) + ")");
    for (const auto& w : m.waypoints) {
      if (!inside(w[0], w[1]))
        fail(f + "motion.waypoints", "waypoint (" + num(w[0]) + ", " + num(w[1]) + ") outside the arena");
    }
  }
  std::vector<Primitive> prims = wallsOf(s.arena);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    for (const Primitive& p : primitivesOf(s.obstacles[i], static_cast<int>(i))) prims.push_back(p);
  }
  for (const Primitive& p : prims) {
    if (p.z_min_m >= body.height_m || p.z_max_m <= 0.0) continue;
    const std::string what = p.obstacle < 0 ? std::string("an arena wall")
                                            : "obstacles[" + std::to_string(p.obstacle) + "] (" +
                                                  toString(s.obstacles[static_cast<std::size_t>(p.obstacle)].type) + ")";
    if (p.footprintDistance(s.start_x_m, s.start_y_m) < body.radius_m)
      fail("start", "the robot at (" + num(s.start_x_m) + ", " + num(s.start_y_m) + ") is inside " + what);
    if (p.footprintDistance(s.goal_x_m, s.goal_y_m) < body.radius_m)
      fail("goal", "the robot at (" + num(s.goal_x_m) + ", " + num(s.goal_y_m) + ") is inside " + what);
  }
}

bool isSolvable(const Scenario& s, const RobotBody& body, double cell, double margin, double goal_tol) {
  if (!(cell > 0.0) || margin < cell / std::sqrt(2.0) - 1e-12) {
    throw Error("isSolvable: margin " + num(margin) + " must be >= cell/sqrt(2) (cell " + num(cell) + ")");
  }
  const double X = 0.5 * s.arena.size_x_m, Y = 0.5 * s.arena.size_y_m;
  const int nx = static_cast<int>(std::ceil(2.0 * X / cell)), ny = static_cast<int>(std::ceil(2.0 * Y / cell));
  auto cx = [&](int i) { return -X + (i + 0.5) * cell; };
  auto cy = [&](int j) { return -Y + (j + 0.5) * cell; };
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  std::vector<Primitive> prims = wallsOf(s.arena);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    for (const Primitive& p : primitivesOf(s.obstacles[i], static_cast<int>(i))) prims.push_back(p);
  }
  const double need = body.radius_m + margin;
  for (const Primitive& p : prims) {
    if (p.z_min_m >= body.height_m || p.z_max_m <= 0.0) continue;
    const auto b = p.footprintBounds();
    const int i0 = std::max(0, static_cast<int>(std::floor((b[0] - need + X) / cell)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((b[2] + need + X) / cell)));
    const int j0 = std::max(0, static_cast<int>(std::floor((b[1] - need + Y) / cell)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((b[3] + need + Y) / cell)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        auto& cellv = blocked[static_cast<std::size_t>(j * nx + i)];
        if (!cellv && p.footprintDistance(cx(i), cy(j)) < need) cellv = 1;
      }
    }
  }
  std::vector<std::uint8_t> seen(blocked.size(), 0);
  std::deque<int> queue;
  // Seeds: free cells whose centre the robot reaches from the start in a straight line.
  const double sx = s.start_x_m, sy = s.start_y_m;
  const double start_clear = planarClearance(prims, sx, sy, body.height_m) - body.radius_m;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const auto k = static_cast<std::size_t>(j * nx + i);
      if (blocked[k]) continue;
      const double d = std::hypot(cx(i) - sx, cy(j) - sy);
      // Clearance along the segment is at least min(start, cell) clearance minus half its length.
      if (d <= cell && start_clear >= 0.5 * d) {
        seen[k] = 1;
        queue.push_back(static_cast<int>(k));
      }
    }
  }
  const double reach = goal_tol - cell;
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    const int i = k % nx, j = k / nx;
    if (std::hypot(cx(i) - s.goal_x_m, cy(j) - s.goal_y_m) <= reach) return true;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nx || jj >= ny) continue;
        const auto kk = static_cast<std::size_t>(jj * nx + ii);
        if (blocked[kk] || seen[kk]) continue;
        seen[kk] = 1;
        queue.push_back(static_cast<int>(kk));
      }
    }
  }
  return false;
}

std::vector<CurriculumLevel> RandomScenarioConfig::defaultCurriculum() {
  //        obstacles, goal min, goal max, between, share_3d, moving
  return {{2, 0.5, 1.0, 0, 0.5, 0},
          {4, 1.0, 2.0, 1, 0.5, 0},
          {6, 1.0, 3.0, 1, 0.5, 0},
          {8, 2.0, 3.0, 2, 0.6, 0},
          {12, 3.0, 4.5, 3, 0.6, 0}};
}

RandomScenarioConfig RandomScenarioConfig::fromYaml(const YAML::Node& n) {
  RandomScenarioConfig c;
  if (!n || n.IsNull()) return c;
  auto line = [](const YAML::Node& x) { return " (line " + std::to_string(x.Mark().line + 1) + ")"; };
  auto num = [&](const YAML::Node& x, const std::string& field) {
    try {
      return x.as<double>();
    } catch (const YAML::Exception&) {
      throw Error("random." + field + ": expected a number" + line(x));
    }
  };
  if (!n.IsMap()) throw Error("random: expected a map" + line(n));
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (k == "arena") {
      for (const auto& a : v) {
        const std::string ak = a.first.Scalar();
        if (ak == "size" && a.second.IsSequence() && a.second.size() == 2) {
          c.arena.size_x_m = num(a.second[0], "arena.size");
          c.arena.size_y_m = num(a.second[1], "arena.size");
        } else if (ak == "wall_height") {
          c.arena.wall_height_m = num(a.second, "arena.wall_height");
        } else if (ak == "wall_thickness") {
          c.arena.wall_thickness_m = num(a.second, "arena.wall_thickness");
        } else {
          throw Error("random.arena: unknown or malformed key '" + ak + "'" + line(a.first));
        }
      }
    } else if (k == "levels") {
      if (!v.IsSequence() || v.size() == 0) throw Error("random.levels: expected a non-empty list" + line(v));
      c.levels.clear();
      for (std::size_t i = 0; i < v.size(); ++i) {
        CurriculumLevel L;
        const std::string f = "levels[" + std::to_string(i) + "]";
        for (const auto& e : v[i]) {
          const std::string ek = e.first.Scalar();
          if (ek == "obstacles") L.num_obstacles = static_cast<int>(num(e.second, f + ".obstacles"));
          else if (ek == "goal_distance" && e.second.IsSequence() && e.second.size() == 2) {
            L.min_goal_distance_m = num(e.second[0], f + ".goal_distance");
            L.max_goal_distance_m = num(e.second[1], f + ".goal_distance");
          } else if (ek == "between") L.num_between = static_cast<int>(num(e.second, f + ".between"));
          else if (ek == "share_3d") L.share_3d = num(e.second, f + ".share_3d");
          else if (ek == "moving") L.num_moving = static_cast<int>(num(e.second, f + ".moving"));
          else throw Error("random." + f + ": unknown or malformed key '" + ek + "'" + line(e.first));
        }
        if (L.num_obstacles < 0 || L.num_between < 0 || L.num_moving < 0 || L.num_between > L.num_obstacles ||
            !(L.min_goal_distance_m > 0.0) || L.max_goal_distance_m < L.min_goal_distance_m ||
            !(L.share_3d >= 0.0 && L.share_3d <= 1.0)) {
          throw Error("random." + f + ": inconsistent values" + line(v[i]));
        }
        c.levels.push_back(L);
      }
    } else if (k == "start_clearance") {
      c.start_clearance_m = num(v, "start_clearance");
    } else if (k == "start_yaw_spread") {
      c.start_yaw_spread_deg = num(v, "start_yaw_spread");
    } else if (k == "max_attempts") {
      c.max_attempts = static_cast<int>(num(v, "max_attempts"));
    } else {
      throw Error("random: unknown key '" + k + "'" + line(kv.first));
    }
  }
  return c;
}

Family parseFamily(const std::string& name) {
  if (name == "random") return Family::Random;
  if (name == "office") return Family::Office;
  if (name == "coffee") return Family::Coffee;
  throw Error("family: unknown scenario family '" + name + "' (expected random, office or coffee)");
}

const char* toString(Family f) {
  switch (f) {
    case Family::Random: return "random";
    case Family::Office: return "office";
    case Family::Coffee: return "coffee";
  }
  return "?";
}


bool operator==(const MotionSpec& a, const MotionSpec& b) {
  return a.waypoints == b.waypoints && a.speed_mps == b.speed_mps;
}
bool operator==(const ObstacleSpec& a, const ObstacleSpec& b) {
  return a.type == b.type && a.x_m == b.x_m && a.y_m == b.y_m && a.yaw_deg == b.yaw_deg &&
         a.size_x_m == b.size_x_m && a.size_y_m == b.size_y_m && a.radius_m == b.radius_m &&
         a.height_m == b.height_m && a.z_m == b.z_m && a.motion == b.motion;
}
bool operator==(const ArenaSpec& a, const ArenaSpec& b) {
  return a.size_x_m == b.size_x_m && a.size_y_m == b.size_y_m && a.wall_height_m == b.wall_height_m &&
         a.wall_thickness_m == b.wall_thickness_m;
}
bool operator==(const Scenario& a, const Scenario& b) {
  return a.name == b.name && a.family == b.family && a.seed == b.seed && a.level == b.level &&
         a.arena == b.arena && a.start_x_m == b.start_x_m && a.start_y_m == b.start_y_m &&
         a.start_yaw_deg == b.start_yaw_deg && a.goal_x_m == b.goal_x_m && a.goal_y_m == b.goal_y_m &&
         a.obstacles == b.obstacles;
}

}  // namespace drqn::sim

