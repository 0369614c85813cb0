// The start scan: its schedule (steps, direction), the wrapper's hand-over to the inner policy,
// and the closed loop in an empty arena (the robot turns on the spot and ends facing the goal).
#include "drqn/nav/eval/evaluate.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/nav/control/scan.hpp"
#include "drqn/sim/robot.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <vector>

namespace drqn::nav {
namespace {

constexpr double kPi = 3.14159265358979323846;

ScanConfig on(double turn_deg = 360.0) {
  ScanConfig c;
  c.enabled = true;
  c.turn_deg = turn_deg;
  return c;
}

sim::Observation bearing(float b) {
  sim::Observation o;
  o.state = {3.0f, b, 0.f, 0.f};
  return o;
}

std::vector<int> run(StartScan& scan, float b, int n) {
  std::vector<int> out;
  for (int k = 0; k < n; ++k) out.push_back(scan.step(b));
  return out;
}

TEST(StartScan, OnceRoundThenToTheGoalAtTheTopTurnRate) {
  StartScan scan(on(), 0.2);
  // Goal ahead: 2π / (0.9 rad/s · 0.2 s) = 34.9 -> 35 steps of (0, +0.9).
  std::vector<int> expected(35, 6);
  expected.push_back(-1);
  expected.push_back(-1);
  EXPECT_EQ(run(scan, 0.0f, 37), expected);
  EXPECT_EQ(scan.steps(), 35);
  EXPECT_FALSE(scan.scanning());
  // A goal 0.9 rad to the right: (2π + 0.9) / 0.18 = 39.9 -> 40 steps of (0, -0.9); the bearing
  // is read at the first step only.
  scan.reset();
  EXPECT_EQ(scan.steps(), 0);
  EXPECT_EQ(scan.step(-0.9f), 0);
  EXPECT_TRUE(scan.scanning());
  EXPECT_EQ(scan.steps(), 40);
  EXPECT_EQ(run(scan, 0.5f, 39), std::vector<int>(39, 0));
  EXPECT_EQ(scan.step(0.5f), -1);
  // 1 rad to the left, a 90° scan: (π/2 + 1) / 0.18 = 14.3 -> 14 steps.
  StartScan quarter(on(90.0), 0.2);
  EXPECT_EQ(quarter.step(1.0f), 6);
  EXPECT_EQ(quarter.steps(), 14);
  // A 0.1 s period: twice the steps.
  StartScan fast(on(), 0.1);
  fast.step(0.0f);
  EXPECT_EQ(fast.steps(), 70);
}

TEST(StartScan, OffOrNoTurnNeverActs) {
  StartScan off(ScanConfig{}, 0.2);
  EXPECT_EQ(off.step(1.0f), -1);
  EXPECT_EQ(off.steps(), 0);
  StartScan none(on(0.0), 0.2);
  EXPECT_EQ(none.step(0.05f), -1);  // 0.05 / 0.18 rounds to 0 steps
  EXPECT_FALSE(none.scanning());
}

TEST(ScanPolicy, TheInnerPolicyStartsAfterTheScanAndAgainAfterReset) {
  ScanPolicy p(std::make_unique<ScriptedPolicy>(std::vector<int>{9, 10, 11}), on(), 0.2);
  std::vector<int> expected(35, 6);
  for (int a : {9, 10, 11, 11}) expected.push_back(a);
  std::vector<int> got, scanned;
  for (int k = 0; k < 39; ++k) {
    got.push_back(p.act(bearing(0.0f)));
    scanned.push_back(p.driver() == Driver::Scan);
    EXPECT_NE(p.driver(), Driver::Fallback);
    EXPECT_NE(p.driver(), Driver::Tracker);
  }
  EXPECT_EQ(got, expected);
  std::vector<int> expected_scanned(35, 1);
  expected_scanned.resize(39, 0);
  EXPECT_EQ(scanned, expected_scanned);
  // A clone continues independently; reset() scans again and restarts the inner policy.
  auto copy = p.clone();
  EXPECT_EQ(copy->act(bearing(0.0f)), 11);
  p.reset();
  EXPECT_EQ(p.act(bearing(-0.2f)), 0);
  EXPECT_EQ(p.scan().steps(), 36);  // (2π + 0.2) / 0.18 = 36.0
  for (int k = 1; k < 36; ++k) p.act(bearing(0.0f));
  EXPECT_EQ(p.act(bearing(0.0f)), 9);
  EXPECT_EQ(p.name(), "scripted+scan");
  EXPECT_THROW(ScanPolicy(nullptr, on(), 0.2), Error);
  EXPECT_THROW(ScanPolicy(std::make_unique<ScriptedPolicy>(std::vector<int>{0}), on(), 0.0), Error);
}

TEST(ScanPolicy, TheRobotTurnsOnTheSpotAndEndsFacingTheGoal) {
  sim::Scenario s;
  s.name = "empty";
  s.arena.size_x_m = s.arena.size_y_m = 10.0;
  s.start_x_m = -2.0;
  s.goal_x_m = 2.0;
  s.goal_y_m = 1.5;
  sim::EnvConfig env;
  env.noise.enabled = false;
  env.scenario.fixed = s;
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  // Bearing atan2(1.5, 4) = 0.3588 rad: (2π + 0.3588) / 0.18 = 36.9 -> 37 steps to the left,
  // then straight ahead (action 24) to the goal.
  const auto r = runEpisodes(env, ScanPolicy(std::make_unique<ScriptedPolicy>(std::vector<int>{24}), on(), 0.2), opt);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].success);
  EXPECT_EQ(r[0].scanSteps(), 37);
  EXPECT_EQ(r[0].fallbackSteps(), 0);
  ASSERT_GT(r[0].trajectory.size(), 38u);
  for (int k = 0; k < 37; ++k) {
    EXPECT_EQ(r[0].actions[k], 6) << "step " << k;
    EXPECT_EQ(r[0].drivers[k], Driver::Scan) << "step " << k;
  }
  EXPECT_EQ(r[0].drivers[37], Driver::Policy);
  const sim::Pose2D after = r[0].trajectory[37];
  EXPECT_NEAR(after.x_m, -2.0, 1e-9);
  EXPECT_NEAR(after.y_m, 0.0, 1e-9);
  const double heading = std::remainder(37 * 0.18, 2 * kPi);
  EXPECT_NEAR(after.yaw_rad, heading, 1e-9);
  EXPECT_LT(std::fabs(heading - std::atan2(1.5, 4.0)), 0.09);  // within half a step of the goal's bearing
  // Straight on: the goal comes within 0.3 m after ceil((4.272 - 0.3) / 0.12) = 34 steps.
  EXPECT_EQ(r[0].steps, 37 + 34);
}

TEST(ScanConfig, KeysAndBadValuesAreNamed) {
  const ScanConfig c = ScanConfig::fromYaml(YAML::Load("{enabled: true, turn: 180}"));
  EXPECT_TRUE(c.enabled);
  EXPECT_DOUBLE_EQ(c.turn_deg, 180.0);
  EXPECT_FALSE(ScanConfig::fromYaml(YAML::Node()).enabled);
  auto message = [](const char* yaml) {
    try {
      ScanConfig::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{turns: 10}").find("unknown key 'turns'"), std::string::npos);
  EXPECT_NE(message("{turn: -10}").find("turn = -10"), std::string::npos);
  EXPECT_NE(message("{turn: 800}").find("[0, 720]"), std::string::npos);
  EXPECT_NE(message("{turn: abc}").find("scan.turn: bad value 'abc'"), std::string::npos);
  EXPECT_NE(message("[1, 2]").find("expected a map"), std::string::npos);
}

}  // namespace
}  // namespace drqn::nav
