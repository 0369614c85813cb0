// The Dynamic Window Approach on hand-built costmaps (DESIGN.md layout: row 0 is 3 m ahead,
// column 0 is 3 m to the left, the robot's centre at the corner of rows/columns 29 and 30).
#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/eval/evaluate.hpp"
#include "drqn/sim/robot.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace drqn::nav {
namespace {

constexpr int kN = 60;
constexpr double kRes = 0.1;

struct Map {
  std::vector<std::uint8_t> cells = std::vector<std::uint8_t>(kN * kN, costmap::FREE);
  Map() {
    for (int r = 28; r < 32; ++r)
      for (int c = 28; c < 32; ++c) at(r, c) = costmap::FOOTPRINT;
  }
  std::uint8_t& at(int r, int c) { return cells[static_cast<std::size_t>(r * kN + c)]; }
  /// Marks every cell whose centre lies in the robot-frame box [x0, x1) x [y0, y1).
  Map& box(double x0, double x1, double y0, double y1, std::uint8_t value = costmap::OBSTACLE) {
    for (int r = 0; r < kN; ++r) {
      const double x = 3.0 - kRes * (r + 0.5);
      for (int c = 0; c < kN; ++c) {
        const double y = 3.0 - kRes * (c + 0.5);
        if (x >= x0 && x < x1 && y >= y0 && y < y1) at(r, c) = value;
      }
    }
    return *this;
  }
};

std::array<float, 4> goalAt(double x, double y, double v = 0.0, double w = 0.0) {
  return {static_cast<float>(std::hypot(x, y)), static_cast<float>(std::atan2(y, x)), static_cast<float>(v),
          static_cast<float>(w)};
}

// Oracle: does the robot disk (radius 0.25 m) overlap an obstacle cell anywhere along the
// command held for `horizon` seconds? Sampled every millisecond, exact disk-square overlap.
bool rolloutHits(const Map& map, int action, double horizon) {
  const sim::Velocity vel = sim::actionVelocity(action);
  std::vector<std::array<double, 2>> cells;  // the cells a 0.6 m/s rollout could reach
  for (int r = 0; r < kN; ++r) {
    for (int c = 0; c < kN; ++c) {
      const double cx = 3.0 - kRes * (r + 0.5), cy = 3.0 - kRes * (c + 0.5);
      if (map.cells[static_cast<std::size_t>(r * kN + c)] == costmap::OBSTACLE &&
          std::hypot(cx, cy) < 0.6 * horizon + 0.25 + 0.1)
        cells.push_back({cx, cy});
    }
  }
  for (int k = 1; k <= static_cast<int>(std::lround(horizon / 0.001)); ++k) {
    const sim::Pose2D p = sim::integrateUnicycle({}, vel, k * 0.001);
    for (const auto& cell : cells) {
      const double dx = std::max(std::fabs(p.x_m - cell[0]) - 0.05, 0.0);
      const double dy = std::max(std::fabs(p.y_m - cell[1]) - 0.05, 0.0);
      if (dx * dx + dy * dy < 0.25 * 0.25) return true;
    }
  }
  return false;
}

TEST(Dwa, DrivesStraightAtFullSpeedWhenFree) {
  DwaPolicy dwa;
  const Map free;
  EXPECT_EQ(dwa.plan(free.cells.data(), goalAt(3.0, 0.0)), 24);  // (0.6, 0)
  EXPECT_EQ(dwa.plan(free.cells.data(), goalAt(3.0, 0.0, 0.6, 0.0)), 24);
  const auto& c = dwa.candidates();
  ASSERT_EQ(c.size(), 28u);
  for (const auto& k : c) EXPECT_TRUE(k.admissible) << k.action;
  EXPECT_DOUBLE_EQ(c[24].heading, 1.0);
  EXPECT_DOUBLE_EQ(c[24].clearance, 1.0);
  EXPECT_DOUBLE_EQ(c[24].velocity, 1.0);
  EXPECT_FALSE(dwa.recovering());
}

TEST(Dwa, TurnsTowardAGoalOnEitherSide) {
  DwaPolicy dwa;
  const Map free;
  const int left = dwa.plan(free.cells.data(), goalAt(1.0, 2.0));
  EXPECT_GT(sim::actionVelocity(left).w_radps, 0.0) << left;
  const int right = dwa.plan(free.cells.data(), goalAt(1.0, -2.0));
  EXPECT_LT(sim::actionVelocity(right).w_radps, 0.0) << right;
  // Mirror images give mirrored commands.
  EXPECT_EQ(left % 7, 6 - right % 7);
  EXPECT_EQ(left / 7, right / 7);
}

TEST(Dwa, TurnsAwayFromAWallAhead) {
  DwaPolicy dwa;
  // A wall 0.5-0.6 m ahead from 2 m to the right to 0.2 m to the left of the robot's axis: open
  // on the left. Goal straight ahead behind it. Even at 0.2 m/s, 1.5 s straight on would reach
  // it, so slowing down is no way out.
  Map open_left;
  open_left.box(0.5, 0.6, -2.0, 0.2);
  const int a = dwa.plan(open_left.cells.data(), goalAt(3.0, 0.0));
  EXPECT_FALSE(dwa.candidates()[24].admissible);  // straight ahead hits the wall
  EXPECT_GT(sim::actionVelocity(a).w_radps, 0.0) << a;
  EXPECT_FALSE(rolloutHits(open_left, a, dwa.config().horizon_s)) << a;
  // The mirror image: open on the right (a new episode: no recovery direction kept).
  dwa.reset();
  Map open_right;
  open_right.box(0.5, 0.6, -0.2, 2.0);
  const int b = dwa.plan(open_right.cells.data(), goalAt(3.0, 0.0));
  EXPECT_LT(sim::actionVelocity(b).w_radps, 0.0) << b;
  EXPECT_EQ(a % 7, 6 - b % 7);
  EXPECT_EQ(a / 7, b / 7);
}

// A dead end: walls 0.3 m ahead and 0.3 m on either side of the robot's centre (their cells'
// edges at exactly robot radius + margin), open only behind.
Map deadEnd() {
  Map m;
  m.box(0.3, 0.4, -0.5, 0.5);   // ahead
  m.box(-0.6, 0.4, 0.3, 0.4);   // left
  m.box(-0.6, 0.4, -0.4, -0.3); // right
  return m;
}

TEST(Dwa, TurnsInPlaceInADeadEnd) {
  DwaPolicy dwa;
  const Map m = deadEnd();
  for (const auto& k : (dwa.plan(m.cells.data(), goalAt(3.0, 0.0)), dwa.candidates())) {
    EXPECT_EQ(k.admissible, k.v_mps == 0.0) << k.action;  // only turning in place
  }
  EXPECT_TRUE(dwa.recovering());
  EXPECT_EQ(dwa.plan(m.cells.data(), goalAt(3.0, 0.0)), 6);  // (0, +0.9): toward the goal's side
  // The direction is kept while recovering, even when the goal moves to the other side.
  EXPECT_EQ(dwa.plan(m.cells.data(), goalAt(3.0, -0.5)), 6);
  dwa.reset();
  EXPECT_EQ(dwa.plan(m.cells.data(), goalAt(3.0, -0.5)), 0);  // (0, −0.9)
  // Once a forward command is admissible again, recovery ends.
  const Map free;
  EXPECT_EQ(dwa.plan(free.cells.data(), goalAt(3.0, 0.0)), 24);
  EXPECT_FALSE(dwa.recovering());
}

TEST(Dwa, StopsInADeadEndWithoutRecovery) {
  DwaConfig c;
  c.recovery_rotation = false;
  DwaPolicy dwa(c);
  const Map m = deadEnd();
  EXPECT_EQ(dwa.plan(m.cells.data(), goalAt(3.0, 0.0)), 3);  // (0, 0): facing the goal, stand
  // Goal 45° left: turn in place toward it, at the rate whose 1.5 s rollout ends nearest the
  // goal direction (0.6 rad/s: 0.9 rad; 0.9 rad/s would overshoot to 1.35 rad).
  EXPECT_EQ(dwa.plan(m.cells.data(), goalAt(2.0, 2.0)), 5);
}

TEST(Dwa, NeverPicksACommandThatHitsWhenASafeOneExists) {
  // Random maps of scattered boxes, random goals and velocities (seed 7): whenever some
  // command's rollout stays clear, the chosen one does.
  sim::Rng rng(7);
  DwaPolicy dwa;
  int checked = 0, blocked_somewhere = 0;
  for (int trial = 0; trial < 150; ++trial) {
    Map m;
    const int boxes = rng.uniformInt(1, 8);
    for (int b = 0; b < boxes; ++b) {
      const double x = rng.uniform(-1.5, 2.0), y = rng.uniform(-1.5, 1.5);
      const double sx = rng.uniform(0.1, 0.8), sy = rng.uniform(0.1, 0.8);
      // keep the robot's own disk (and the margin) free
      if (std::hypot(std::max(std::fabs(x + sx / 2) - sx / 2, 0.0), std::max(std::fabs(y + sy / 2) - sy / 2, 0.0)) < 0.35)
        continue;
      m.box(x, x + sx, y, y + sy);
    }
    const double gd = rng.uniform(0.5, 4.0), gb = rng.uniform(-3.1, 3.1);
    const int a_now = rng.uniformInt(0, 27);
    const sim::Velocity now = sim::actionVelocity(a_now);
    const int a = dwa.plan(m.cells.data(), goalAt(gd * std::cos(gb), gd * std::sin(gb), now.v_mps, now.w_radps));
    bool any_safe = false, any_hit = false;
    for (int k = 0; k < 28; ++k) {
      const bool hit = rolloutHits(m, k, dwa.config().horizon_s);
      any_safe |= !hit;
      any_hit |= hit;
    }
    blocked_somewhere += any_hit;
    if (!any_safe) continue;
    ++checked;
    EXPECT_FALSE(rolloutHits(m, a, dwa.config().horizon_s)) << "trial " << trial << " action " << a << " (seed 7)";
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(blocked_somewhere, 30);  // the maps do block some commands
}

TEST(Dwa, UnknownCellsShortenTheFreePathOrBlockWhenAsked) {
  // Unknown space 0.3-1.5 m straight ahead, 1 m wide.
  Map m;
  m.box(0.3, 1.5, -0.5, 0.5, costmap::UNKNOWN);
  DwaConfig c;
  c.unknown = DwaConfig::Unknown::Free;
  DwaPolicy ignore(c);
  EXPECT_EQ(ignore.plan(m.cells.data(), goalAt(3.0, 0.0)), 24);
  EXPECT_DOUBLE_EQ(ignore.candidates()[24].free_path_m, c.free_path_cap_m);
  // Default (clearance): still admissible, but the free path ends at the unknown cells.
  DwaPolicy prefer_known;
  prefer_known.plan(m.cells.data(), goalAt(3.0, 0.0));
  EXPECT_TRUE(prefer_known.candidates()[24].admissible);
  EXPECT_LT(prefer_known.candidates()[24].free_path_m, 0.1);
  c.unknown = DwaConfig::Unknown::Obstacle;
  DwaPolicy careful(c);
  EXPECT_NE(careful.plan(m.cells.data(), goalAt(3.0, 0.0)), 24);
  EXPECT_FALSE(careful.candidates()[24].admissible);
}

TEST(Dwa, ActUsesTheNewestOfTheStackedMaps) {
  Map wall;
  wall.box(0.3, 0.4, -3.0, 3.0);  // a wall right ahead, in the oldest frames only
  const Map free;
  sim::Observation obs;
  for (int i = 0; i < 2; ++i) obs.maps.insert(obs.maps.end(), wall.cells.begin(), wall.cells.end());
  obs.maps.insert(obs.maps.end(), free.cells.begin(), free.cells.end());
  obs.state = goalAt(3.0, 0.0);
  DwaPolicy dwa;
  EXPECT_EQ(dwa.act(obs), 24);
  obs.maps.resize(100);
  EXPECT_THROW(dwa.act(obs), Error);
}

TEST(Dwa, ConfigFromYamlAndErrors) {
  const DwaConfig c = DwaConfig::fromYaml(
      YAML::Load("{horizon: 2.0, heading_weight: 0.5, unknown: obstacle, recovery_rotation: false}"));
  EXPECT_DOUBLE_EQ(c.horizon_s, 2.0);
  EXPECT_DOUBLE_EQ(c.heading_weight, 0.5);
  EXPECT_EQ(c.unknown, DwaConfig::Unknown::Obstacle);
  EXPECT_FALSE(c.recovery_rotation);
  EXPECT_DOUBLE_EQ(c.velocity_weight, DwaConfig{}.velocity_weight);
  auto message = [](const char* yaml) {
    try {
      DwaConfig::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{horizn: 2}").find("dwa.horizn: unknown key"), std::string::npos);
  EXPECT_NE(message("{horizon: -1}").find("dwa.horizon"), std::string::npos);
  EXPECT_NE(message("{horizon: long}").find("dwa.horizon: not a number"), std::string::npos);
  EXPECT_NE(message("{recovery_rotation: 3}").find("dwa.recovery_rotation"), std::string::npos);
  EXPECT_NE(message("{unknown: maybe}").find("dwa.unknown"), std::string::npos);
  EXPECT_NE(message("{heading_weight: 0, clearance_weight: 0, velocity_weight: 0}").find("weights"),
            std::string::npos);
  const auto path = drqn::test::tempDir() / "drqn_test_dwa.yaml";
  std::ofstream(path) << "# a DWA parameter file\ndwa:\n  horizon: 1.0\n";
  EXPECT_DOUBLE_EQ(DwaConfig::load(path.string()).horizon_s, 1.0);
  EXPECT_THROW(DwaConfig::load("/nonexistent/dwa.yaml"), Error);
}

// In the simulator: a box between start and goal that the straight-to-goal policy drives into;
// DWA goes around it.
TEST(Dwa, AvoidsABoxInTheSimulator) {
  sim::Scenario s;
  s.name = "box";
  s.arena.size_x_m = s.arena.size_y_m = 10.0;
  s.start_x_m = -2.0;
  s.goal_x_m = 2.0;
  sim::ObstacleSpec box;
  box.type = sim::ObstacleType::Box;
  box.size_x_m = box.size_y_m = 0.6;
  box.height_m = 0.5;
  s.obstacles.push_back(box);
  sim::EnvConfig env;
  env.noise.enabled = false;
  env.scenario.fixed = s;
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  const auto greedy = runEpisodes(env, GreedyGoalPolicy(), opt);
  ASSERT_EQ(greedy.size(), 1u);
  EXPECT_TRUE(greedy[0].collision);
  const auto dwa = runEpisodes(env, DwaPolicy(DwaConfig{}, env.costmap), opt);
  ASSERT_EQ(dwa.size(), 1u);
  EXPECT_TRUE(dwa[0].success) << "steps " << dwa[0].steps << (dwa[0].collision ? " collision" : " timeout");
}

}  // namespace
}  // namespace drqn::nav
