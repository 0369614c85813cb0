#include "drqn/nav/eval/evaluate.hpp"
#include "drqn/sim/env.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace drqn::nav {
namespace {

// An empty 10 m x 10 m arena: the walls stay more than 1 m away, so r_safety is 0.
sim::EnvConfig emptyArena(double goal_x) {
  sim::Scenario s;
  s.name = "empty";
  s.arena.size_x_m = s.arena.size_y_m = 10.0;
  s.start_x_m = -2.0;
  s.goal_x_m = goal_x;
  sim::EnvConfig env;
  env.noise.enabled = false;
  env.scenario.fixed = s;
  return env;
}

TEST(Evaluate, ScriptedEpisodesGiveHandComputedMetrics) {
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  // Straight at 0.6 m/s (action 24): 0.12 m per step toward a goal 1.2 m ahead. After step 8
  // the distance is 0.24 m < 0.3 m: success. Return 7 * (200 * 0.12 - 5) + (500 - 5) = 628.
  const auto success = runEpisodes(emptyArena(-0.8), ScriptedPolicy({24}), opt);
  ASSERT_EQ(success.size(), 1u);
  EXPECT_TRUE(success[0].success);
  EXPECT_EQ(success[0].steps, 8);
  EXPECT_NEAR(success[0].episode_return, 628.0, 1e-6);
  EXPECT_NEAR(success[0].time_s, 1.6, 1e-12);
  EXPECT_EQ(success[0].trajectory.size(), 9u);
  // Turning in place at 0.9 rad/s (action 6) for 200 steps: only r_step, -1000; |dω| = 0.9 once.
  const auto timeout = runEpisodes(emptyArena(2.0), ScriptedPolicy({6}), opt);
  ASSERT_EQ(timeout.size(), 1u);
  EXPECT_TRUE(timeout[0].timeout);
  EXPECT_FALSE(timeout[0].collision);
  EXPECT_EQ(timeout[0].steps, 200);
  EXPECT_NEAR(timeout[0].episode_return, -1000.0, 1e-6);
  EXPECT_NEAR(timeout[0].sum_abs_dw, 0.9, 1e-12);

  std::vector<EpisodeResult> both = {success[0], timeout[0]};
  const Metrics m = summarize("scripted", both);
  EXPECT_EQ(m.episodes, 2);
  EXPECT_DOUBLE_EQ(m.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(m.timeout_rate, 0.5);
  EXPECT_DOUBLE_EQ(m.collision_rate, 0.0);
  EXPECT_NEAR(m.expected_return, (628.0 - 1000.0) / 2, 1e-6);
  EXPECT_NEAR(m.reach_time, 1.6, 1e-12);
  EXPECT_NEAR(m.aavc, 0.9 / 208.0, 1e-12);
  EXPECT_EQ(m.steps, 208);
}

// The steps a fallback drove, through the waypoint wrapper: turning in place keeps the goal
// distance, so with a 3-step window and 2 fallback steps the fallback drives steps k with
// k mod 5 in {3, 4} (k = 0 ... 199): 80 steps, the last one included.
TEST(Evaluate, StepsOfTheFallbackAreCounted) {
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  RecoveryConfig rc;
  rc.enabled = true;
  rc.window_steps = 3;
  rc.fallback_steps = 2;
  const sim::EnvConfig env = emptyArena(2.0);
  WaypointConfig wc;
  wc.enabled = true;
  const WaypointPolicy policy(
      std::make_unique<RecoveryPolicy>(std::make_unique<ScriptedPolicy>(std::vector<int>{6}),
                                       std::make_unique<ScriptedPolicy>(std::vector<int>{0}), rc),
      wc, env.costmap);
  const auto r = runEpisodes(env, policy, opt);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].steps, 200);
  ASSERT_EQ(r[0].drivers.size(), 200u);
  EXPECT_EQ(r[0].fallbackSteps(), 80);
  for (std::size_t k = 0; k < 200; ++k) {
    EXPECT_EQ(r[0].drivers[k], k % 5 >= 3 ? Driver::Fallback : Driver::Policy) << "step " << k;
    EXPECT_EQ(r[0].actions[k], k % 5 >= 3 ? 0 : 6) << "step " << k;
  }
  EXPECT_EQ(r[0].trackerSteps(), 0);
  const auto plain = runEpisodes(env, ScriptedPolicy({6}), opt);
  EXPECT_EQ(plain[0].fallbackSteps(), 0);
  // A policy whose tracker drove every other step: those steps hold 2.
  class HalfTracked : public ScriptedPolicy {
   public:
    HalfTracked() : ScriptedPolicy({6}) {}
    int act(const sim::Observation& o) override {
      ++k_;
      return ScriptedPolicy::act(o);
    }
    std::unique_ptr<Policy> clone() const override { return std::make_unique<HalfTracked>(*this); }
    Driver driver() const override { return k_ % 2 == 0 ? Driver::Tracker : Driver::Policy; }

   private:
    int k_ = 0;
  };
  const auto tracked = runEpisodes(env, HalfTracked(), opt);
  EXPECT_EQ(tracked[0].trackerSteps(), 100);
  EXPECT_EQ(tracked[0].fallbackSteps(), 100);
  EXPECT_EQ(tracked[0].drivers[0], Driver::Policy);
  EXPECT_EQ(tracked[0].drivers[1], Driver::Tracker);
  EXPECT_EQ(plain[0].drivers.size(), 200u);
}

// runEpisodes hands each step's costmap through the scan and the recovery wrappers to a fine
// planner (which throws without it); in an empty arena it steers like the coarse one.
TEST(Evaluate, FineWaypointsSeeTheCostmapOfEveryStep) {
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  const sim::EnvConfig env = emptyArena(2.0);
  RecoveryConfig rc;
  rc.enabled = true;
  ScanConfig sc;
  sc.enabled = true;
  auto run = [&](bool fine) {
    WaypointConfig wc;
    wc.enabled = true;
    wc.fine = fine;
    auto steered = std::make_unique<WaypointPolicy>(
        std::make_unique<RecoveryPolicy>(std::make_unique<GreedyGoalPolicy>(), std::make_unique<GreedyGoalPolicy>(), rc),
        wc, env.costmap);
    return runEpisodes(env, ScanPolicy(std::move(steered), sc, env.robot.period_s), opt);
  };
  const auto fine = run(true), coarse = run(false);
  ASSERT_EQ(fine.size(), 1u);
  EXPECT_TRUE(fine[0].success);
  EXPECT_EQ(fine[0].actions, coarse[0].actions);
}

TEST(Evaluate, CollisionIsCountedAndEndsTheEpisode) {
  sim::EnvConfig env = emptyArena(2.0);
  sim::ObstacleSpec box;
  box.type = sim::ObstacleType::Box;
  box.x_m = -0.5;
  box.size_x_m = box.size_y_m = 0.4;
  box.height_m = 0.5;
  env.scenario.fixed->obstacles.push_back(box);
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  const auto r = runEpisodes(env, ScriptedPolicy({24}), opt);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].collision);
  EXPECT_FALSE(r[0].success);
  const Metrics m = summarize("box", r);
  EXPECT_DOUBLE_EQ(m.collision_rate, 1.0);
  EXPECT_TRUE(std::isnan(m.reach_time));
}

TEST(Evaluate, ThreadCountDoesNotChangeResults) {
  sim::EnvConfig env;
  env.scenario.family = sim::Family::Random;
  env.scenario.level = 1;
  EvalOptions one, two;
  one.episodes = two.episodes = 6;
  one.threads = 1;
  two.threads = 2;
  const auto a = runEpisodes(env, GreedyGoalPolicy(), one);
  const auto b = runEpisodes(env, GreedyGoalPolicy(), two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].actions, b[i].actions) << "episode " << i;
    EXPECT_EQ(a[i].episode_return, b[i].episode_return);
  }
}

TEST(Evaluate, JsonHasTheContractKeys) {
  Metrics m;
  m.scenario = "random";
  m.episodes = 2;
  m.success_rate = 0.5;
  m.reach_time = std::nan("");
  const std::string json = metricsJson({m});
  for (const char* key : {"\"scenario\"", "\"episodes\"", "\"success_rate\"", "\"collision_rate\"",
                          "\"timeout_rate\"", "\"expected_return\"", "\"reach_time\": null", "\"aavc\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

TEST(ScriptedPolicy, RejectsBadActions) {
  EXPECT_THROW(ScriptedPolicy({}), Error);
  EXPECT_THROW(ScriptedPolicy({3, 28}), Error);
  EXPECT_THROW(ScriptedPolicy({-1}), Error);
}

}  // namespace
}  // namespace drqn::nav
