/// @file test_env.cpp  The environment: reward terms on scripted rollouts against hand
/// computation, episode ends, observation contents, determinism with 1 and 2 threads.
#include "drqn/sim/env.hpp"
#include "drqn/sim/vector_env.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace drqn::sim;

namespace {
constexpr int kForward = 24;  // v = 0.6, w = 0

EnvConfig fixedConfig(const Scenario& s) {
  EnvConfig c;
  c.noise.enabled = false;
  c.scenario.fixed = s;
  return c;
}
}  // namespace

TEST(Env, ProgressStepAndSafetyTermsMatchHandComputation) {
  // Start at the origin facing +x; a box beside the path at x in [1.0, 1.5], y in [0.6, 1.0].
  Scenario s = test::emptyArena(10.0);
  s.goal_x_m = 3.0;
  s.goal_y_m = 0.0;
  s.obstacles.push_back(test::boxAt(1.25, 0.8, 0.5, 0.4, 0.8));
  Env env(fixedConfig(s));
  const Observation o0 = env.reset(0);
  EXPECT_FLOAT_EQ(o0.state[0], 3.0f);
  EXPECT_FLOAT_EQ(o0.state[1], 0.0f);
  EXPECT_EQ(o0.state[2], 0.0f);
  auto clearance = [](double x) {  // robot boundary to the box's nearest corner (1.0, 0.6)
    const double dx = std::max(0.0, 1.0 - x);
    return std::hypot(dx, 0.6) - 0.25;
  };
  double x = 0.0;
  for (int k = 1; k <= 5; ++k) {
    const StepResult r = env.step(kForward);
    const double nx = x + 0.12;
    EXPECT_NEAR(r.info.pose.x_m, nx, 1e-12);
    EXPECT_NEAR(r.info.terms.goal, 200.0 * ((3.0 - x) - (3.0 - nx)), 1e-9);
    EXPECT_EQ(r.info.terms.collision, 0.0);
    EXPECT_EQ(r.info.terms.step, -5.0);
    const double d0 = clearance(x), d1 = clearance(nx);
    EXPECT_NEAR(r.info.clearance_m, d1, 1e-12);
    const double safety = d1 < 1.0 ? -100.0 * (d0 - d1) : 0.0;
    EXPECT_NEAR(r.info.terms.safety, safety, 1e-9) << "step " << k;
    EXPECT_NEAR(r.reward, r.info.terms.goal + r.info.terms.safety - 5.0, 1e-9);
    EXPECT_FALSE(r.terminated);
    EXPECT_FALSE(r.truncated);
    EXPECT_FLOAT_EQ(r.observation.state[2], 0.6f);
    EXPECT_FLOAT_EQ(r.observation.state[3], 0.0f);
    x = nx;
  }
  // Step 1 by hand: d0 = hypot(1.0, 0.6) - 0.25 = 0.916190, d1 = hypot(0.88, 0.6) - 0.25 =
  // 0.815082: r_safety = -100 * 0.101108 = -10.1108; r_goal = 200 * 0.12 = 24; r_step = -5.
  Env env2(fixedConfig(s));
  env2.reset(0);
  const StepResult r1 = env2.step(kForward);
  EXPECT_NEAR(r1.info.terms.goal, 24.0, 1e-9);
  EXPECT_NEAR(r1.info.terms.safety, -100.0 * ((std::sqrt(1.36) - 0.25) - (std::sqrt(0.88 * 0.88 + 0.36) - 0.25)), 1e-9);
  EXPECT_NEAR(r1.reward, 24.0 - 10.1108 - 5.0, 1e-4);
}

TEST(Env, SafetyTermOnlyBelowThreshold) {
  Scenario s = test::emptyArena(10.0);
  s.goal_x_m = 3.0;
  s.obstacles.push_back(test::boxAt(4.0, 0.0, 0.5, 0.5, 0.8));  // 3.75 m ahead, far
  EnvConfig c = fixedConfig(s);
  Env env(c);
  env.reset(0);
  EXPECT_EQ(env.step(kForward).info.terms.safety, 0.0);
  c.reward.safety_active_below_m = std::numeric_limits<double>::infinity();
  Env always(c);
  always.reset(0);
  EXPECT_NEAR(always.step(kForward).info.terms.safety, -100.0 * 0.12, 1e-9);
}

TEST(Env, ScriptedRolloutIntoTableTopEndsInCollision) {
  // Round table, top radius 0.5 at 0.75 m, foot at x = 1.2: the top's edge is at x = 0.7.
  Scenario s = test::emptyArena(10.0);
  s.goal_x_m = 3.0;
  s.obstacles.push_back(test::roundTableAt(1.2, 0.0, 0.5, 0.75));
  Env env(fixedConfig(s));
  env.reset(0);
  StepResult r;
  for (int k = 0; k < 3; ++k) {
    r = env.step(kForward);
    ASSERT_FALSE(r.terminated);
  }
  r = env.step(kForward);  // sub-steps x = 0.39, 0.42, 0.45 (touching), 0.48: overlap
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(r.info.collision);
  EXPECT_FALSE(r.info.success);
  EXPECT_EQ(r.info.terms.collision, -500.0);
  EXPECT_NEAR(r.info.pose.x_m, 0.48, 1e-12);
  // The foot is 0.72 m from the robot's centre: only the top was hit.
  EXPECT_GT(1.2 - r.info.pose.x_m, 0.25 + 0.04);
  EXPECT_EQ(r.info.clearance_m, 0.0);
  EXPECT_NEAR(r.info.terms.goal, 200.0 * 0.12, 1e-9);
  const double d_prev = 1.2 - 0.36 - 0.5 - 0.25;  // 0.09
  EXPECT_NEAR(r.info.terms.safety, -100.0 * (d_prev - 0.0), 1e-9);
  EXPECT_NEAR(r.reward, 24.0 - 500.0 - 9.0 - 5.0, 1e-9);
  EXPECT_THROW(env.step(kForward), Error);
}

TEST(Env, ArrivalWithin30CentimetresEndsWithGoalReward) {
  Scenario s = test::emptyArena(10.0);
  s.goal_x_m = 0.5;
  Env env(fixedConfig(s));
  env.reset(0);
  StepResult r = env.step(kForward);  // 0.38 m left
  EXPECT_FALSE(r.terminated);
  r = env.step(kForward);  // 0.26 m < 0.3 m
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.info.success);
  EXPECT_EQ(r.info.terms.goal, 500.0);
  EXPECT_NEAR(r.reward, 500.0 - 5.0, 1e-9);
  EXPECT_NEAR(r.info.goal_distance_m, 0.26, 1e-12);
}

TEST(Env, TimeoutAfter200Steps) {
  Scenario s = test::emptyArena(10.0);
  Env env(fixedConfig(s));
  env.reset(0);
  for (int k = 1; k < 200; ++k) {
    const StepResult r = env.step(0);  // turn on the spot
    ASSERT_FALSE(r.terminated || r.truncated) << "step " << k;
  }
  const StepResult r = env.step(0);
  EXPECT_FALSE(r.terminated);
  EXPECT_TRUE(r.truncated);
  EXPECT_TRUE(r.info.timeout);
  EXPECT_EQ(r.info.step, 200);
  EXPECT_NEAR(r.observation.state[3], -0.9f, 1e-6);
}

TEST(Env, ObservationCarriesCostmapsAndGoalInPolarForm) {
  Scenario s = test::emptyArena(10.0);
  s.goal_x_m = -2.0;
  s.goal_y_m = 2.0;
  s.obstacles.push_back(test::boxAt(2.0, 0.0, 0.4, 1.0, 0.8));
  Env env(fixedConfig(s));
  const Observation o = env.reset(0);
  ASSERT_EQ(o.maps.size(), 3u * 60u * 60u);
  EXPECT_NEAR(o.state[0], std::sqrt(8.0), 1e-6);
  EXPECT_NEAR(o.state[1], 3.0 * 3.14159265358979 / 4.0, 1e-6);  // atan2(2, -2): behind-left
  // Frames repeat at reset; the box 1.8 m ahead is an obstacle in front of the robot.
  EXPECT_TRUE(std::equal(o.maps.begin(), o.maps.begin() + 3600, o.maps.begin() + 3600));
  int obstacle = 0, unknown = 0;
  for (int i = 2 * 3600; i < 3 * 3600; ++i) {
    obstacle += o.maps[static_cast<std::size_t>(i)] == 255;
    unknown += o.maps[static_cast<std::size_t>(i)] == 128;
  }
  EXPECT_GT(obstacle, 3);
  EXPECT_GT(unknown, 1000);  // behind the robot
  // Row 30 - 18..20 = 10..12 (x = 1.8-2.0 m ahead), columns 25..34 (y = +-0.5 m).
  int box_cells = 0;
  for (int r = 10; r <= 12; ++r)
    for (int c = 26; c <= 33; ++c) box_cells += o.maps[static_cast<std::size_t>(2 * 3600 + r * 60 + c)] == 255;
  EXPECT_GT(box_cells, 4);
}

TEST(Env, SameSeedSameBytes) {
  EnvConfig c;  // noise on, random family
  c.scenario.level = 4;
  Env a(c), b(c);
  Observation oa = a.reset(123), ob = b.reset(123);
  EXPECT_EQ(oa.maps, ob.maps);
  Rng actions(99);
  for (int k = 0; k < 40 && !a.episodeOver(); ++k) {
    const int act = actions.uniformInt(0, 27);
    const StepResult ra = a.step(act), rb = b.step(act);
    ASSERT_EQ(ra.observation.maps, rb.observation.maps) << "step " << k;
    ASSERT_EQ(ra.observation.state, rb.observation.state);
    ASSERT_EQ(ra.reward, rb.reward);
  }
  Env d(c);
  EXPECT_NE(d.reset(124).maps, oa.maps);
}

TEST(VectorEnv, DeterministicWith1And2Threads) {
  VectorEnvConfig c;
  c.num_envs = 4;
  c.env.scenario.level = 2;
  c.env.max_steps = 25;  // several auto-resets within the run
  auto run = [&](int threads) {
    c.threads = threads;
    VectorEnv v(c);
    std::vector<std::uint8_t> bytes;
    std::vector<double> rewards;
    BatchObservation o = v.reset(2024);
    bytes.insert(bytes.end(), o.maps.begin(), o.maps.end());
    Rng actions(5);
    int resets = 0;
    for (int k = 0; k < 60; ++k) {
      std::vector<int> a(4);
      for (int& x : a) x = actions.uniformInt(0, 27);
      const BatchStep s = v.step(a);
      bytes.insert(bytes.end(), s.observation.maps.begin(), s.observation.maps.end());
      const auto* st = reinterpret_cast<const std::uint8_t*>(s.observation.states.data());
      bytes.insert(bytes.end(), st, st + s.observation.states.size() * sizeof(float));
      rewards.insert(rewards.end(), s.rewards.begin(), s.rewards.end());
      for (int i = 0; i < 4; ++i) {
        if (s.terminated[static_cast<std::size_t>(i)] || s.truncated[static_cast<std::size_t>(i)]) {
          ++resets;
          EXPECT_EQ(s.final_observations[static_cast<std::size_t>(i)].maps.size(), 3u * 3600u);
        } else {
          EXPECT_TRUE(s.final_observations[static_cast<std::size_t>(i)].maps.empty());
        }
      }
    }
    EXPECT_GE(resets, 8);
    return std::make_pair(bytes, rewards);
  };
  const auto one = run(1), two = run(2);
  EXPECT_EQ(one.first.size(), two.first.size());
  EXPECT_TRUE(one.first == two.first) << "observations differ between 1 and 2 threads";
  EXPECT_TRUE(one.second == two.second) << "rewards differ between 1 and 2 threads";
}

TEST(VectorEnv, RejectsBadInput) {
  VectorEnvConfig c;
  c.num_envs = 2;
  VectorEnv v(c);
  EXPECT_THROW(v.step({1, 2}), Error);  // before reset
  v.reset(1);
  EXPECT_THROW(v.step({1}), Error);
  EXPECT_THROW(v.step({1, 28}), Error);
  c.num_envs = 0;
  EXPECT_THROW(VectorEnv bad(c), Error);
}
