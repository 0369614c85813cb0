/// @file scenario_generate.cpp  The three scenario generators: random (by curriculum level),
/// office-like and coffee-like, each reproducible from its seed.
#include "drqn/core/math.hpp"
#include "drqn/sim/scenario.hpp"
#include "scenario_detail.hpp"

#include <algorithm>
#include <cmath>

namespace drqn::sim {

using core::kPi;
using detail::boundingRadius;
using detail::kDeg;
using detail::q1;
using detail::q3;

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

}  // namespace drqn::sim
