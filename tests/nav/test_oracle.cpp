#include "drqn/nav/train/oracle.hpp"

#include "drqn/core/math.hpp"
#include "drqn/nav/eval/evaluate.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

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

// emptyRoom() with a wall across it at x = 0, from y = -3 to 2: the gap is y in (2, 3).
sim::Scenario gapRoom() {
  sim::Scenario s = emptyRoom();
  sim::ObstacleSpec wall;
  wall.type = sim::ObstacleType::Box;
  wall.y_m = -0.5;
  wall.size_x_m = 0.2;
  wall.size_y_m = 5.0;
  wall.height_m = 1.0;
  s.obstacles.push_back(wall);
  return s;
}

// Lets the oracle drive from `obs` for up to 400 steps: whether it reached the goal (a collision
// fails the test).
bool drivesToTheGoal(sim::Env& env, OraclePolicy& oracle, sim::Observation obs) {
  for (int k = 0; k < 400; ++k) {
    const sim::StepResult r = env.step(oracle.act(obs));
    obs = r.observation;
    if (r.terminated || r.truncated) {
      EXPECT_FALSE(r.info.collision) << "step " << k;
      return r.info.success;
    }
  }
  return false;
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
  sim::Env env;
  env.reset(gapRoom(), 1);
  OraclePolicy oracle;
  oracle.attach(&env);
  oracle.reset();
  EXPECT_EQ(oracle.costToGo(0.0, 0.0), std::numeric_limits<double>::infinity());
  EXPECT_LT(oracle.clearanceAt(0.0, 0.0), 0.0);
  const double through_gap = 2.0 * std::hypot(2.0, 2.5);
  EXPECT_GE(oracle.costToGo(-2.0, 0.0), through_gap - 0.05);
  EXPECT_LE(oracle.costToGo(-2.0, 0.0), 2.0 * through_gap);
  // Driven, it goes through the gap to the goal without touching the wall.
  EXPECT_TRUE(drivesToTheGoal(env, oracle, env.observation()));
}

// The wall with the gap of FieldGoesThroughTheGap behind the robot at the start: planned on what
// the costmap has shown, the field at the start is the open room's; once the robot has turned on
// the spot to face the wall, it is the way through the gap, as the all-seeing oracle's is from the
// start; driven, it reaches the goal without touching the wall.
TEST(Oracle, ARouteOnWhatWasShownLearnsTheWallOnceSeen) {
  sim::Scenario s = gapRoom();
  s.start_yaw_deg = 180.0;
  sim::Env env;
  sim::Observation obs = env.reset(s, 1);
  OracleConfig seen_config;
  seen_config.route = OracleRoute::Seen;
  OraclePolicy truth, seen(seen_config);
  truth.attach(&env);
  truth.reset();
  seen.attach(&env);
  seen.reset();
  const double through_gap = 2.0 * std::hypot(2.0, 2.5);
  EXPECT_GE(truth.costToGo(-2.0, 0.0), through_gap - 0.05);
  EXPECT_LE(seen.costToGo(-2.0, 0.0), 1.083 * 4.0 + 0.05);  // the open room's
  EXPECT_LT(seen.clearanceAt(0.0, 0.0), 0.0);               // its held paths still know the wall
  const int turn_left = 6;                                  // 0 m/s, +0.9 rad/s
  ASSERT_EQ(perception::actionVelocity(turn_left).v_mps, 0.0);
  for (int k = 0; k < 18; ++k) {
    (void)seen.act(obs);
    obs = env.step(turn_left).observation;
  }
  (void)seen.act(obs);
  EXPECT_LT(std::fabs(core::wrapAngle(env.pose().yaw_rad)), 0.3);  // facing the wall
  EXPECT_NEAR(seen.costToGo(-2.0, 0.0), truth.costToGo(-2.0, 0.0), 0.05);
  EXPECT_TRUE(drivesToTheGoal(env, seen, obs));
}

// A post beside the way, out of the camera's view at the start (36 degrees off the heading,
// 0.56 m away: outside the 57 degree frustum and nearer than its 0.8 m range): the all-seeing
// oracle drives past it as close as the field allows; with unseen_margin 0.25 the held paths
// keep 0.25 m from the post's edge cells (their centres lie within half a cell, 0.025 m, of
// the post) while the costmap does not show it.
double closestApproach(const OracleConfig& config, bool* reached) {
  sim::Scenario s = emptyRoom();
  sim::ObstacleSpec post;
  post.type = sim::ObstacleType::Box;
  post.x_m = -1.5;
  post.y_m = 0.38;
  post.size_x_m = 0.1;
  post.size_y_m = 0.1;
  post.height_m = 1.0;
  s.obstacles.push_back(post);
  sim::Env env;
  sim::Observation obs = env.reset(s, 1);
  OraclePolicy oracle(config);
  oracle.attach(&env);
  oracle.reset();
  auto clearance = [&] {  // robot boundary to the post's footprint
    const core::Pose2D p = env.pose();
    const double dx = std::max(std::fabs(p.x_m - post.x_m) - 0.05, 0.0);
    const double dy = std::max(std::fabs(p.y_m - post.y_m) - 0.05, 0.0);
    return std::hypot(dx, dy) - env.config().robot.body.radius_m;
  };
  double closest = clearance();
  *reached = false;
  for (int k = 0; k < 400; ++k) {
    const sim::StepResult r = env.step(oracle.act(obs));
    obs = r.observation;
    closest = std::min(closest, clearance());
    if (r.terminated || r.truncated) {
      *reached = r.info.success;
      break;
    }
  }
  return closest;
}

TEST(Oracle, KeepsAWiderBerthFromWhatTheCostmapDoesNotShow) {
  bool reached = false;
  const double all_seeing = closestApproach(OracleConfig{}, &reached);
  EXPECT_TRUE(reached);
  EXPECT_NEAR(all_seeing, 0.08, 0.005);  // straight on: 0.38 - 0.05 - 0.25
  OracleConfig wary;
  wary.unseen_margin_m = 0.25;
  const double student_view = closestApproach(wary, &reached);
  EXPECT_TRUE(reached);
  EXPECT_GE(student_view, 0.25 - 0.025 - 1e-9);
}

// The goal behind the robot, 10 degrees to its right (start yaw 170 degrees in the open room):
// the oracle turns right. With commit 0.1 m, a robot already turning left keeps turning left (the
// left turn's end heading is 20 degrees further from the goal: 0.15 x 0.35 = 0.05 m of score);
// a robot turning right, or not turning, gets the right turn; without commit every robot does.
// With the goal 90 degrees to the right, turning left scores 0.16 m worse: beyond commit.
TEST(Oracle, CommitKeepsTheTurnWhereTheOtherWayIsNearlyAsGood) {
  auto label = [](double yaw_deg, double w_now, double commit) {
    sim::Scenario s = emptyRoom();
    s.start_x_m = 0.0;
    s.start_yaw_deg = yaw_deg;
    sim::Env env;
    sim::Observation obs = env.reset(s, 1);
    OracleConfig config;
    config.commit_m = commit;
    OraclePolicy oracle(config);
    oracle.attach(&env);
    oracle.reset();
    obs.state[3] = static_cast<float>(w_now);
    return perception::actionVelocity(oracle.act(obs)).w_radps;
  };
  EXPECT_LT(label(170.0, 0.0, 0.0), 0.0);
  EXPECT_LT(label(170.0, 0.6, 0.0), 0.0);
  EXPECT_LT(label(170.0, 0.0, 0.1), 0.0);
  EXPECT_LT(label(170.0, -0.6, 0.1), 0.0);
  EXPECT_GT(label(170.0, 0.6, 0.1), 0.0);
  EXPECT_LT(label(90.0, 0.6, 0.1), 0.0);
  EXPECT_GT(label(90.0, 0.6, 1.0), 0.0);
}

// commit_on: label keeps the oracle's own previous label's turn, not the robot's. At 170 degrees
// (the goal 10 degrees to the right) a robot turning left gets the right turn from a fresh
// oracle; after a left label at -170 degrees (the goal 10 degrees to the left), a robot turning
// right gets the left turn, the other way round from commit_on: turn.
TEST(Oracle, CommitOnLabelKeepsItsOwnPreviousTurn) {
  auto labels = [](OracleCommit on, double w_now) {
    sim::Scenario s = emptyRoom();
    s.start_x_m = 0.0;
    OracleConfig config;
    config.commit_m = 0.1;
    config.commit_on = on;
    OraclePolicy oracle(config);
    sim::Env env;
    oracle.attach(&env);
    s.start_yaw_deg = 170.0;
    sim::Observation obs = env.reset(s, 1);
    oracle.reset();
    obs.state[3] = static_cast<float>(w_now);
    const double fresh = perception::actionVelocity(oracle.act(obs)).w_radps;
    oracle.reset();
    s.start_yaw_deg = -170.0;
    obs = env.reset(s, 1);
    const double first = perception::actionVelocity(oracle.act(obs)).w_radps;
    s.start_yaw_deg = 170.0;
    obs = env.reset(s, 1);
    obs.state[3] = static_cast<float>(-w_now);
    const double then = perception::actionVelocity(oracle.act(obs)).w_radps;
    return std::array<double, 3>{fresh, first, then};
  };
  const auto own = labels(OracleCommit::Label, 0.6);
  EXPECT_LT(own[0], 0.0);
  EXPECT_GT(own[1], 0.0);
  EXPECT_GT(own[2], 0.0);
  const auto robot = labels(OracleCommit::Turn, 0.6);
  EXPECT_GT(robot[0], 0.0);
  EXPECT_GT(robot[1], 0.0);
  EXPECT_LT(robot[2], 0.0);
  EXPECT_EQ(OracleConfig::fromYaml(YAML::Load("{commit_on: label}")).commit_on, OracleCommit::Label);
}

// Label margins: 0 for the label, graded by score elsewhere. Facing the goal in the open, the
// margins are symmetric in the turn and grow with it; facing a wall, the actions whose held path
// is not clear get the full margin (255).
TEST(Oracle, LabelMarginsGradeTheOtherActionsByScore) {
  OracleConfig config;
  config.margin_scale_m = 2.0;
  {
    sim::Env env;
    sim::Observation obs = env.reset(emptyRoom(), 1);
    OraclePolicy oracle(config);
    oracle.attach(&env);
    oracle.reset();
    std::uint8_t m[perception::kNumActions];
    EXPECT_THROW(oracle.labelMargins(0, m), Error);  // before act()
    const int label = oracle.act(obs);
    EXPECT_EQ(label, perception::actionIndex(0.6, 0.0));
    oracle.labelMargins(label, m);
    EXPECT_EQ(m[label], 0);
    for (int v = 0; v < 4; ++v) {
      for (int w = 0; w < 3; ++w) EXPECT_EQ(m[7 * v + w], m[7 * v + 6 - w]) << v << " " << w;  // ω ↔ −ω
      for (int w = 3; w < 6; ++w) EXPECT_LT(m[7 * v + w], m[7 * v + w + 1]) << v << " " << w;  // more turn, more margin
      EXPECT_LT(m[7 * v + 6], 255);  // all clear, none beyond the scale
    }
    EXPECT_GT(m[perception::actionIndex(0.0, 0.0)], m[perception::actionIndex(0.6, 0.3)]);
    EXPECT_THROW(oracle.labelMargins(28, m), Error);
  }
  {
    sim::Scenario s = gapRoom();
    s.start_x_m = -0.45;  // 0.1 m from the wall's face: straight on is not clear
    s.start_y_m = -1.0;
    sim::Env env;
    sim::Observation obs = env.reset(s, 1);
    OraclePolicy oracle(config);
    oracle.attach(&env);
    oracle.reset();
    const int label = oracle.act(obs);
    std::uint8_t m[perception::kNumActions];
    oracle.labelMargins(label, m);
    EXPECT_EQ(m[label], 0);
    EXPECT_TRUE(oracle.isClear(label));
    int unclear = 0;
    for (int a = 0; a < perception::kNumActions; ++a) {
      if (a == label) continue;
      if (!oracle.isClear(a)) {
        EXPECT_EQ(m[a], 255) << a;
        ++unclear;
      }
    }
    EXPECT_FALSE(oracle.isClear(perception::actionIndex(0.6, 0.0)));
    EXPECT_GT(unclear, 0);
  }
  OraclePolicy plain;
  std::uint8_t m[perception::kNumActions];
  EXPECT_THROW(plain.labelMargins(0, m), Error);  // margin_scale 0
}

TEST(Oracle, KeysReadAndRefuseBadValues) {
  const OracleConfig c = OracleConfig::fromYaml(YAML::Load("{unseen_margin: 0.3, margin: 0.05}"));
  EXPECT_EQ(c.unseen_margin_m, 0.3);
  EXPECT_EQ(c.margin_m, 0.05);
  EXPECT_EQ(c.soft_m, OracleConfig{}.soft_m);
  auto message = [](const char* yaml) {
    try {
      OracleConfig::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{unseen: 0.3}").find("oracle: unknown key 'unseen'"), std::string::npos);
  EXPECT_NE(message("{unseen_margin: -1}").find("unseen_margin"), std::string::npos);
  EXPECT_EQ(OracleConfig::fromYaml(YAML::Load("{route: seen}")).route, OracleRoute::Seen);
  EXPECT_EQ(OracleConfig{}.route, OracleRoute::Truth);
  EXPECT_NE(message("{commit_on: robot}").find("commit_on"), std::string::npos);
  EXPECT_NE(message("{route: map}").find("route"), std::string::npos);
  EXPECT_EQ(OracleConfig::fromYaml(YAML::Load("{commit: 0.1}")).commit_m, 0.1);
  EXPECT_NE(message("{commit: -0.1}").find("commit"), std::string::npos);
  EXPECT_EQ(OracleConfig::fromYaml(YAML::Load("{margin_scale: 0.3}")).margin_scale_m, 0.3);
  EXPECT_NE(message("{margin_scale: -1}").find("margin_scale"), std::string::npos);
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

// The evaluation's oracle beside the policy: the oracle agrees with itself at every step; the
// straight-to-goal policy, blind to the desks, does not; the steps fall into clearance bins.
TEST(Oracle, AgreementBesideThePolicyCountsEveryStep) {
  EXPECT_EQ(OracleAgreement::bin(0.0), 0);
  EXPECT_EQ(OracleAgreement::bin(0.149), 0);
  EXPECT_EQ(OracleAgreement::bin(0.15), 1);
  EXPECT_EQ(OracleAgreement::bin(0.299), 1);
  EXPECT_EQ(OracleAgreement::bin(0.3), 2);
  EXPECT_EQ(OracleAgreement::bin(-0.1), 0);
  EXPECT_TRUE(OracleAgreement::nearlyEqual(7 + 3, 7 + 3));
  EXPECT_TRUE(OracleAgreement::nearlyEqual(7 + 3, 7 + 4));
  EXPECT_TRUE(OracleAgreement::nearlyEqual(7 + 3, 7 + 2));
  EXPECT_FALSE(OracleAgreement::nearlyEqual(7 + 3, 7 + 5));
  EXPECT_FALSE(OracleAgreement::nearlyEqual(7 + 3, 14 + 3));  // another speed
  EXPECT_FALSE(OracleAgreement::nearlyEqual(6, 7));           // the fastest left turn of one speed, the
                                                              // fastest right of the next
  sim::EnvConfig config;
  config.scenario.family = sim::Family::Office;
  EvalOptions options;
  options.episodes = 3;
  options.first_seed = 1000;
  options.threads = 1;
  options.oracle_agreement = OracleConfig{};
  auto total = [](const std::array<std::int64_t, OracleAgreement::kBins>& v) { return v[0] + v[1] + v[2]; };
  for (const auto& r : runEpisodes(config, OraclePolicy{}, options)) {
    EXPECT_EQ(total(r.agreement.steps), r.steps);
    EXPECT_EQ(r.agreement.agreed, r.agreement.steps);
    EXPECT_EQ(r.agreement.near, r.agreement.steps);
    EXPECT_EQ(total(r.agreement.unclear), 0);  // its own choices keep its clearance
  }
  OracleAgreement greedy;
  long long steps = 0;
  for (const auto& r : runEpisodes(config, GreedyGoalPolicy{}, options)) {
    greedy.add(r.agreement);
    steps += r.steps;
  }
  EXPECT_EQ(total(greedy.steps), steps);
  EXPECT_LT(total(greedy.agreed), steps);
  EXPECT_GT(total(greedy.agreed), 0);
  EXPECT_GE(total(greedy.near), total(greedy.agreed));
  EXPECT_LE(total(greedy.near), steps);
  EXPECT_GT(total(greedy.unclear), 0);  // it drives into the desks
  EXPECT_LT(total(greedy.unclear), steps);
  const std::string text = oracleAgreementText("office", greedy);
  EXPECT_EQ(text.rfind("office: ", 0), 0u) << text;
  EXPECT_NE(text.find("clearance under 0.15 m"), std::string::npos) << text;
  EXPECT_NE(text.find("; actions not clear "), std::string::npos) << text;
}

}  // namespace
}  // namespace drqn::nav
