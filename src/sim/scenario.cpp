/// @file scenario.cpp  Obstacle expansion, validation, solvability and the three generators.
#include "drqn/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

namespace drqn::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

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

double q3(double v) { return std::round(v * 1000.0) / 1000.0; }
double q1(double v) { return std::round(v * 10.0) / 10.0; }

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

double boundingRadius(const ObstacleSpec& o) {
  switch (o.type) {
    case ObstacleType::Cylinder:
    case ObstacleType::RoundTable:
    case ObstacleType::RoundChair:
      return o.radius_m;
    default:
      return 0.5 * std::hypot(o.size_x_m, o.size_y_m);
  }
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

namespace {

ObstacleSpec randomObstacle(Rng& rng, bool want3d, double x, double y) {
  ObstacleSpec o;
  o.x_m = q3(x);
  o.y_m = q3(y);
  o.yaw_deg = q1(rng.uniform(-180.0, 180.0));
  if (want3d) {
    const int k = rng.uniformInt(0, 4);
    switch (k) {
      case 0:
        o.type = ObstacleType::Desk;
        o.size_x_m = q3(rng.uniform(1.0, 1.6));
        o.size_y_m = q3(rng.uniform(0.6, 0.8));
        o.height_m = q3(rng.uniform(0.72, 0.78));
        break;
      case 1:
        o.type = ObstacleType::RoundTable;
        o.yaw_deg = 0.0;
        o.radius_m = q3(rng.uniform(0.35, 0.5));
        o.height_m = q3(rng.uniform(0.70, 0.78));
        break;
      case 2:
        o.type = ObstacleType::RoundChair;
        o.yaw_deg = 0.0;
        o.radius_m = q3(rng.uniform(0.18, 0.25));
        o.height_m = q3(rng.uniform(0.42, 0.48));
        break;
      case 3:
        o.type = ObstacleType::Shelf;
        o.size_x_m = q3(rng.uniform(0.8, 1.4));
        o.size_y_m = q3(rng.uniform(0.35, 0.5));
        o.height_m = q3(rng.uniform(0.8, 1.2));
        break;
      default:
        o.type = ObstacleType::Step;
        o.size_x_m = q3(rng.uniform(0.4, 1.0));
        o.size_y_m = q3(rng.uniform(0.3, 0.7));
        o.height_m = q3(rng.uniform(0.05, 0.10));
        break;
    }
  } else if (rng.bernoulli(0.5)) {
    o.type = ObstacleType::Box;
    o.size_x_m = q3(rng.uniform(0.3, 0.8));
    o.size_y_m = q3(rng.uniform(0.3, 0.8));
    o.height_m = q3(rng.uniform(0.4, 1.2));
  } else {
    o.type = ObstacleType::Cylinder;
    o.yaw_deg = 0.0;
    o.radius_m = q3(rng.uniform(0.1, 0.3));
    o.height_m = q3(rng.uniform(0.5, 1.5));
  }
  return o;
}

// Accepts an obstacle if it keeps start and goal free, stays inside the arena and does not
// overlap the bounding circles of the obstacles placed so far.
bool fits(const Scenario& s, const ObstacleSpec& o, double keep_free) {
  const double X = 0.5 * s.arena.size_x_m, Y = 0.5 * s.arena.size_y_m;
  for (const Primitive& p : primitivesOf(o, 0)) {
    const auto b = p.footprintBounds();
    if (b[0] < -X || b[2] > X || b[1] < -Y || b[3] > Y) return false;
    if (p.footprintDistance(s.start_x_m, s.start_y_m) < keep_free) return false;
    if (p.footprintDistance(s.goal_x_m, s.goal_y_m) < keep_free) return false;
  }
  const double r = boundingRadius(o);
  for (const ObstacleSpec& other : s.obstacles) {
    if (std::hypot(other.x_m - o.x_m, other.y_m - o.y_m) < r + boundingRadius(other) + 0.05) return false;
  }
  return true;
}

void addMotion(Rng& rng, const Scenario& s, ObstacleSpec& o) {
  const double X = 0.5 * s.arena.size_x_m - 0.5, Y = 0.5 * s.arena.size_y_m - 0.5;
  const double a = rng.uniform(-kPi, kPi), len = rng.uniform(1.0, 2.0);
  const double wx = std::clamp(o.x_m + len * std::cos(a), -X, X);
  const double wy = std::clamp(o.y_m + len * std::sin(a), -Y, Y);
  o.motion.waypoints = {{q3(wx), q3(wy)}};
  o.motion.speed_mps = q3(rng.uniform(0.2, 0.4));
}

}  // namespace

Scenario generateRandom(std::uint64_t seed, int level, const RandomScenarioConfig& config) {
  if (config.levels.empty()) throw Error("random scenario: no curriculum levels configured");
  level = std::clamp(level, 0, config.finalLevel());
  const CurriculumLevel& L = config.levels[static_cast<std::size_t>(level)];
  Rng rng(mixSeed(seed) ^ (0x52414E44ull + static_cast<std::uint64_t>(level)));
  const RobotBody body;
  const double keep = body.radius_m + config.start_clearance_m;
  Scenario s;
  s.family = "random";
  s.seed = seed;
  s.level = level;
  s.arena = config.arena;
  s.name = "random-" + std::to_string(seed) + "-L" + std::to_string(level);
  const double X = 0.5 * s.arena.size_x_m - keep, Y = 0.5 * s.arena.size_y_m - keep;
  for (int attempt = 0; attempt < config.max_attempts; ++attempt) {
    s.obstacles.clear();
    bool placed = false;
    for (int k = 0; k < 200 && !placed; ++k) {
      s.start_x_m = q3(rng.uniform(-X, X));
      s.start_y_m = q3(rng.uniform(-Y, Y));
      const double d = rng.uniform(L.min_goal_distance_m, L.max_goal_distance_m);
      const double a = rng.uniform(-kPi, kPi);
      s.goal_x_m = q3(s.start_x_m + d * std::cos(a));
      s.goal_y_m = q3(s.start_y_m + d * std::sin(a));
      placed = std::abs(s.goal_x_m) <= X && std::abs(s.goal_y_m) <= Y &&
               s.startGoalDistance() >= L.min_goal_distance_m;
    }
    if (!placed) continue;
    const double bearing = std::atan2(s.goal_y_m - s.start_y_m, s.goal_x_m - s.start_x_m) / kDeg;
    s.start_yaw_deg =
        q1(wrapAngle((bearing + rng.uniform(-config.start_yaw_spread_deg, config.start_yaw_spread_deg)) * kDeg) / kDeg);
    const double dx = s.goal_x_m - s.start_x_m, dy = s.goal_y_m - s.start_y_m;
    const double len = std::hypot(dx, dy);
    int moving_left = L.num_moving;
    for (int n = 0; n < L.num_obstacles; ++n) {
      const bool between = n < L.num_between;
      for (int k = 0; k < 60; ++k) {
        double x, y;
        if (between) {
          const double f = rng.uniform(0.3, 0.75);
          const double lateral = std::clamp(0.3 * rng.normal(), -0.6, 0.6);
          x = s.start_x_m + f * dx - lateral * dy / len;
          y = s.start_y_m + f * dy + lateral * dx / len;
        } else {
          x = rng.uniform(-0.5 * s.arena.size_x_m, 0.5 * s.arena.size_x_m);
          y = rng.uniform(-0.5 * s.arena.size_y_m, 0.5 * s.arena.size_y_m);
        }
        const bool want3d = rng.bernoulli(L.share_3d);
        ObstacleSpec o = randomObstacle(rng, want3d && !(moving_left > 0 && !between), x, y);
        if (!fits(s, o, keep)) continue;
        if (moving_left > 0 && !between) {
          addMotion(rng, s, o);
          --moving_left;
        }
        s.obstacles.push_back(o);
        break;
      }
    }
    if (static_cast<int>(s.obstacles.size()) < L.num_obstacles) continue;
    if (isSolvable(s, body)) return s;
  }
  throw Error("random scenario (seed " + std::to_string(seed) + ", level " + std::to_string(level) +
              "): no solvable layout in " + std::to_string(config.max_attempts) + " attempts");
}

Scenario generateOffice(std::uint64_t seed) {
  Rng rng(mixSeed(seed) ^ 0x4F4646494345ull);
  const RobotBody body;
  const double keep = body.radius_m + 0.25;
  Scenario s;
  s.family = "office";
  s.seed = seed;
  s.name = "office-" + std::to_string(seed);
  s.arena.size_x_m = 8.0;
  s.arena.size_y_m = 7.0;
  const double X = 4.0, Y = 3.5;
  for (int attempt = 0; attempt < 200; ++attempt) {
    s.obstacles.clear();
    const double row_y = q3(rng.uniform(-0.4, 0.4));
    const double depth = q3(rng.uniform(0.65, 0.8));
    const double pass_w = rng.uniform(0.70, 0.85);
    const double pass_x = rng.uniform(-2.2, 2.2);
    // Fill [a, b] with desks from wall to passage, gaps between desks < the robot's width.
    auto fill = [&](double a, double b) {
      const double gap = rng.uniform(0.05, 0.2);
      const double lenv = b - a;
      int n = std::max(1, static_cast<int>(std::round(lenv / 1.5)));
      while (n > 1 && (lenv - (n - 1) * gap) / n < 0.9) --n;
      while ((lenv - (n - 1) * gap) / n > 1.8) ++n;
      const double w = (lenv - (n - 1) * gap) / n;
      for (int k = 0; k < n; ++k) {
        ObstacleSpec d;
        d.type = ObstacleType::Desk;
        d.x_m = q3(a + 0.5 * w + k * (w + gap));
        d.y_m = row_y;
        d.size_x_m = q3(w);
        d.size_y_m = depth;
        d.height_m = q3(rng.uniform(0.72, 0.76));
        s.obstacles.push_back(d);
      }
    };
    const double wall_gap = 0.1;
    fill(-X + wall_gap, pass_x - 0.5 * pass_w);
    fill(pass_x + 0.5 * pass_w, X - wall_gap);
    // Start south, goal north (or the reverse), at least 3 m apart.
    bool ok = false;
    for (int k = 0; k < 100 && !ok; ++k) {
      s.start_x_m = q3(rng.uniform(-X + keep, X - keep));
      s.start_y_m = q3(rng.uniform(-Y + keep, row_y - 0.5 * depth - 1.0));
      s.goal_x_m = q3(rng.uniform(-X + keep, X - keep));
      s.goal_y_m = q3(rng.uniform(row_y + 0.5 * depth + 1.0, Y - keep));
      ok = s.startGoalDistance() >= 3.0 && s.startGoalDistance() <= 5.5;
    }
    if (!ok) continue;
    if (rng.bernoulli(0.5)) {
      std::swap(s.start_x_m, s.goal_x_m);
      std::swap(s.start_y_m, s.goal_y_m);
    }
    const double bearing = std::atan2(s.goal_y_m - s.start_y_m, s.goal_x_m - s.start_x_m) / kDeg;
    s.start_yaw_deg = q1(wrapAngle((bearing + rng.uniform(-45.0, 45.0)) * kDeg) / kDeg);
    // Furniture on both sides: desks and shelves along the walls, chairs near the row.
    for (int side = -1; side <= 1; side += 2) {
      const int n_desks = rng.uniformInt(1, 2);
      for (int k = 0; k < n_desks; ++k) {
        for (int tries = 0; tries < 40; ++tries) {
          ObstacleSpec d;
          d.type = ObstacleType::Desk;
          d.size_x_m = q3(rng.uniform(1.2, 1.6));
          d.size_y_m = q3(rng.uniform(0.65, 0.8));
          d.height_m = q3(rng.uniform(0.72, 0.76));
          d.x_m = q3(rng.uniform(-X + 0.8, X - 0.8));
          d.y_m = q3(side * (Y - 0.5 * d.size_y_m - 0.05));
          if (fits(s, d, keep)) {
            s.obstacles.push_back(d);
            break;
          }
        }
      }
      for (int tries = 0; tries < 40; ++tries) {
        ObstacleSpec sh;
        sh.type = ObstacleType::Shelf;
        sh.size_x_m = q3(rng.uniform(1.0, 1.5));
        sh.size_y_m = q3(rng.uniform(0.35, 0.45));
        sh.height_m = q3(rng.uniform(0.8, 1.1));
        const bool east = rng.bernoulli(0.5);
        sh.yaw_deg = east ? 90.0 : -90.0;  // back panel against the side wall
        sh.x_m = q3(east ? X - 0.5 * sh.size_y_m - 0.02 : -X + 0.5 * sh.size_y_m + 0.02);
        sh.y_m = q3(side > 0 ? rng.uniform(row_y + 1.2, Y - 0.8) : rng.uniform(-Y + 0.8, row_y - 1.2));
        if (fits(s, sh, keep)) {
          s.obstacles.push_back(sh);
          break;
        }
      }
      const int n_chairs = rng.uniformInt(2, 3);
      for (int k = 0; k < n_chairs; ++k) {
        for (int tries = 0; tries < 40; ++tries) {
          ObstacleSpec c;
          c.type = ObstacleType::RoundChair;
          c.radius_m = q3(rng.uniform(0.2, 0.25));
          c.height_m = q3(rng.uniform(0.43, 0.48));
          c.x_m = q3(rng.uniform(-X + 0.4, X - 0.4));
          c.y_m = q3(row_y + side * (0.5 * depth + rng.uniform(0.3, 1.6)));
          if (fits(s, c, keep)) {
            s.obstacles.push_back(c);
            break;
          }
        }
      }
    }
    if (isSolvable(s, body)) return s;
  }
  throw Error("office scenario (seed " + std::to_string(seed) + "): no solvable layout in 200 attempts");
}

Scenario generateCoffee(std::uint64_t seed) {
  Rng rng(mixSeed(seed) ^ 0x434F46464545ull);
  const RobotBody body;
  const double keep = body.radius_m + 0.25;
  Scenario s;
  s.family = "coffee";
  s.seed = seed;
  s.name = "coffee-" + std::to_string(seed);
  s.arena.size_x_m = 8.0;
  s.arena.size_y_m = 8.0;
  const double X = 4.0, Y = 4.0;
  for (int attempt = 0; attempt < 200; ++attempt) {
    s.obstacles.clear();
    s.start_x_m = q3(rng.uniform(-X + keep, X - keep));
    s.start_y_m = q3(rng.uniform(-Y + keep, -Y + 1.0));
    s.goal_x_m = q3(rng.uniform(-X + keep, X - keep));
    s.goal_y_m = q3(rng.uniform(Y - 1.0, Y - keep));
    if (s.startGoalDistance() < 3.0) continue;
    if (rng.bernoulli(0.5)) {
      std::swap(s.start_x_m, s.goal_x_m);
      std::swap(s.start_y_m, s.goal_y_m);
    }
    const double bearing = std::atan2(s.goal_y_m - s.start_y_m, s.goal_x_m - s.start_x_m) / kDeg;
    s.start_yaw_deg = q1(wrapAngle((bearing + rng.uniform(-45.0, 45.0)) * kDeg) / kDeg);
    // Tables on a jittered 3 x 3 grid (some left out), chairs around each.
    for (int gy = -1; gy <= 1; ++gy) {
      for (int gx = -1; gx <= 1; ++gx) {
        if (rng.bernoulli(0.15)) continue;
        ObstacleSpec t;
        t.type = ObstacleType::RoundTable;
        t.radius_m = q3(rng.uniform(0.35, 0.45));
        t.height_m = q3(rng.uniform(0.72, 0.76));
        t.x_m = q3(gx * 2.4 + rng.uniform(-0.3, 0.3));
        t.y_m = q3(gy * 2.3 + rng.uniform(-0.3, 0.3));
        if (!fits(s, t, keep)) continue;
        s.obstacles.push_back(t);
        const int n_chairs = rng.uniformInt(2, 4);
        const double a0 = rng.uniform(-kPi, kPi);
        for (int c = 0; c < n_chairs; ++c) {
          ObstacleSpec ch;
          ch.type = ObstacleType::RoundChair;
          ch.radius_m = q3(rng.uniform(0.18, 0.23));
          ch.height_m = q3(rng.uniform(0.43, 0.48));
          const double a = a0 + c * 2.0 * kPi / n_chairs + rng.uniform(-0.3, 0.3);
          const double dist = t.radius_m + ch.radius_m + rng.uniform(0.05, 0.2);
          ch.x_m = q3(t.x_m + dist * std::cos(a));
          ch.y_m = q3(t.y_m + dist * std::sin(a));
          // Chairs tuck under the table top: only the other obstacles' circles are checked.
          Scenario tmp = s;
          tmp.obstacles.pop_back();
          if (fits(tmp, ch, keep)) s.obstacles.push_back(ch);
        }
      }
    }
    // The direct line must pass a table: the scene stands between start and goal.
    const double dx = s.goal_x_m - s.start_x_m, dy = s.goal_y_m - s.start_y_m;
    const double len2 = dx * dx + dy * dy;
    bool blocked = false;
    for (const ObstacleSpec& o : s.obstacles) {
      if (o.type != ObstacleType::RoundTable) continue;
      const double f = std::clamp(((o.x_m - s.start_x_m) * dx + (o.y_m - s.start_y_m) * dy) / len2, 0.0, 1.0);
      if (std::hypot(s.start_x_m + f * dx - o.x_m, s.start_y_m + f * dy - o.y_m) < o.radius_m + body.radius_m) blocked = true;
    }
    if (!blocked) continue;
    if (isSolvable(s, body)) return s;
  }
  throw Error("coffee scenario (seed " + std::to_string(seed) + "): no solvable layout in 200 attempts");
}

Scenario generate(Family family, std::uint64_t seed, int level, const RandomScenarioConfig& rc) {
  switch (family) {
    case Family::Random: return generateRandom(seed, level, rc);
    case Family::Office: return generateOffice(seed);
    case Family::Coffee: return generateCoffee(seed);
  }
  throw Error("generate: unknown family");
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
