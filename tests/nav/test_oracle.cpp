#include "drqn/nav/train/oracle.hpp"

#include "drqn/nav/eval/evaluate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace drqn::nav {
namespace {

// An empty 6 x 6 m arena, the goal at (2, 0), the robot at (-2, 0) facing it.
sim::Scenario emptyRoom() {
  sim::Scenario s;
  s.arena.size_x_m = 6.0;
  s.arena.size_y_m = 6.0;
  s.start_x_m = -2.0;
  s.goal_x_m = 2.0;
  return s;
}

TEST(Oracle, ActWithoutAnEnvironmentIsAnError) {
  OraclePolicy oracle;
  EXPECT_THROW(oracle.reset(), Error);
  EXPECT_THROW(oracle.act({}), Error);
  OracleConfig bad;
  bad.cell_m = 0.0;
  EXPECT_THROW(OraclePolicy{bad}, Error);
}

// In the open the field is the straight-line distance (an 8-connected grid overestimates it by
// at most 8.3 %), zero at the goal; the clearance is the distance to the nearest wall less the
// radius, within half a cell's diagonal.
TEST(Oracle, FieldInTheOpenIsTheDistanceToTheGoal) {
  sim::Env env;
  env.reset(emptyRoom(), 1);
  OraclePolicy oracle;
  oracle.attach(&env);
  oracle.reset();
  EXPECT_LT(oracle.costToGo(2.0, 0.0), 0.05);
  for (double x : {-2.0, -1.0, 0.0, 1.0}) {
    for (double y : {-1.0, 0.0, 1.0}) {
      const double d = std::hypot(2.0 - x, y);
      EXPECT_GE(oracle.costToGo(x, y), d - 0.05) << x << ", " << y;
      EXPECT_LE(oracle.costToGo(x, y), 1.083 * d + 0.05) << x << ", " << y;
    }
  }
  // (0, 2.6): 0.4 m from the wall at y = 3, so 0.15 m of clearance for the 0.25 m radius.
  EXPECT_NEAR(oracle.clearanceAt(0.0, 2.6), 0.15, 0.036);
  EXPECT_EQ(oracle.costToGo(7.0, 0.0), std::numeric_limits<double>::infinity());
}

// A wall across the room with a 1 m gap at y = 2: the field at the start is at least the length
// of the shortest way through the gap's centre, and the cells of the wall are blocked.
TEST(Oracle, FieldGoesThroughTheGap) {
  sim::Scenario s = emptyRoom();
  sim::ObstacleSpec wall;
  wall.type = sim::ObstacleType::Box;
  wall.x_m = 0.0;
  wall.y_m = -0.5;
  wall.size_x_m = 0.2;
  wall.size_y_m = 5.0;  // y from -3 to 2: the gap is y in (2, 3)
  wall.height_m = 1.0;
  s.obstacles.push_back(wall);
  sim::Env env;
  env.reset(s, 1);
  OraclePolicy oracle;
  oracle.attach(&env);
  oracle.reset();
  EXPECT_EQ(oracle.costToGo(0.0, 0.0), std::numeric_limits<double>::infinity());
  EXPECT_LT(oracle.clearanceAt(0.0, 0.0), 0.0);
  const double through_gap = 2.0 * std::hypot(2.0, 2.5);
  EXPECT_GE(oracle.costToGo(-2.0, 0.0), through_gap - 0.05);
  EXPECT_LE(oracle.costToGo(-2.0, 0.0), 2.0 * through_gap);
  // Driven, it goes through the gap to the goal without touching the wall.
  sim::Observation obs = env.observation();
  bool success = false;
  for (int k = 0; k < 400; ++k) {
    const sim::StepResult r = env.step(oracle.act(obs));
    obs = r.observation;
    if (r.terminated || r.truncated) {
      success = r.info.success;
      EXPECT_FALSE(r.info.collision) << "step " << k;
      break;
    }
  }
  EXPECT_TRUE(success);
}

// The teacher's quality on seeds 1000-1007 of each family (tuning seeds): it reaches the goal in
// every episode, never colliding (on 200 seeds: 100 / 100 / 98.5 %, docs/training.md).
TEST(Oracle, ReachesTheGoalOnTheThreeFamilies) {
  for (const char* family : {"random", "office", "coffee"}) {
    sim::EnvConfig config;
    config.scenario.family = sim::parseFamily(family);
    config.scenario.level = config.scenario.random.finalLevel();
    EvalOptions options;
    options.episodes = 8;
    options.first_seed = 1000;
    options.threads = 2;
    const Metrics m = summarize(family, runEpisodes(config, OraclePolicy{}, options));
    EXPECT_EQ(m.collision_rate, 0.0) << family;
    EXPECT_EQ(m.success_rate, 1.0) << family;
  }
}

}  // namespace
}  // namespace drqn::nav
