// RecoveryPolicy: the fallback drives exactly when the goal distance stalled over the window,
// for the configured steps; both policies see every observation.
#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/sim/env.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <numeric>
#include <vector>

namespace drqn::nav {
namespace {

sim::Observation at(float distance) {
  sim::Observation o;
  o.state = {distance, 0.f, 0.f, 0.f};
  return o;
}

std::vector<int> range(int first, int n) {
  std::vector<int> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), first);
  return v;
}

RecoveryConfig config(int window, double progress, int steps) {
  RecoveryConfig c;
  c.enabled = true;
  c.window_steps = window;
  c.progress_m = progress;
  c.fallback_steps = steps;
  return c;
}

// Actions for the distances; primary plays 0, 1, 2, ..., 13, fallback 14, 15, ..., 27
std::vector<int> drive(RecoveryPolicy& p, const std::vector<float>& distances) {
  std::vector<int> out;
  for (float d : distances) out.push_back(p.act(at(d)));
  return out;
}

RecoveryPolicy counting(const RecoveryConfig& c) {
  return RecoveryPolicy(std::make_unique<ScriptedPolicy>(range(0, 14)), std::make_unique<ScriptedPolicy>(range(14, 14)),
                        c);
}

TEST(Recovery, ProgressKeepsThePrimary) {
  RecoveryPolicy p = counting(config(3, 0.75, 2));
  // 0.25 m per step (exact in float): 0.75 m over every 3-step window.
  const std::vector<float> d = {5.0f, 4.75f, 4.5f, 4.25f, 4.0f, 3.75f, 3.5f, 3.25f};
  EXPECT_EQ(drive(p, d), range(0, 8));
  EXPECT_EQ(p.recoveries(), 0);
  EXPECT_FALSE(p.recovering());
}

TEST(Recovery, AStallHandsOverForTheGivenStepsAndBothPoliciesSeeEveryObservation) {
  RecoveryPolicy p = counting(config(3, 0.3, 2));
  const std::vector<float> d(10, 2.0f);
  // Steps 0-2 fill the window, step 3 sees no progress over 3 steps: the fallback drives
  // steps 3 and 4 (its own 4th and 5th actions), the window restarts at step 5.
  EXPECT_EQ(drive(p, d), (std::vector<int>{0, 1, 2, 17, 18, 5, 6, 7, 22, 23}));
  EXPECT_EQ(p.recoveries(), 2);
  EXPECT_TRUE(p.recovering());
}

TEST(Recovery, ProgressJustShortOfTheThresholdIsAStall) {
  RecoveryPolicy p = counting(config(2, 0.5, 1));
  // 0.5 m over the first window (no stall), 0.4 m over the next (stall at step 3).
  EXPECT_EQ(drive(p, {3.0f, 2.75f, 2.5f, 2.35f, 2.3f}), (std::vector<int>{0, 1, 2, 17, 4}));
  EXPECT_EQ(p.recoveries(), 1);
}

TEST(Recovery, ResetStartsAnEpisodeAndCloneContinuesIndependently) {
  RecoveryPolicy p = counting(config(3, 0.3, 2));
  const std::vector<float> d(4, 1.0f);
  const std::vector<int> first = drive(p, d);
  auto copy = p.clone();
  EXPECT_EQ(copy->act(at(1.0f)), 18);  // inside the recovery, like the original
  EXPECT_EQ(p.act(at(1.0f)), 18);
  p.reset();
  EXPECT_EQ(p.recoveries(), 0);
  EXPECT_EQ(drive(p, d), first);
  EXPECT_EQ(p.name(), "scripted+recovery");
}

// An obstacle 0.3-0.4 m ahead: driving straight at 0.6 m/s (action 24) is vetoed, turning in
// place (action 3) never is.
TEST(Recovery, WithAShieldAVetoedPrimaryActionIsTheFallbacks) {
  const costmap::CostmapConfig geometry;
  ShieldConfig sc;
  sc.enabled = true;
  auto observation = [](bool blocked) {
    sim::Observation o = at(5.0f);
    o.maps.assign(60 * 60, costmap::FREE);
    if (blocked)
      for (int r : {26, 27})
        for (int c : {29, 30}) o.maps[static_cast<std::size_t>(r * 60 + c)] = costmap::OBSTACLE;
    return o;
  };
  RecoveryPolicy forward(std::make_unique<ScriptedPolicy>(std::vector<int>{24}),
                         std::make_unique<ScriptedPolicy>(std::vector<int>{3}), config(1000, 0.3, 1));
  EXPECT_EQ(forward.act(observation(true)), 24);  // no shield: stalls only
  forward.setShield(ActionShield(sc, geometry, 0.25), geometry);
  EXPECT_EQ(forward.act(observation(false)), 24);
  EXPECT_EQ(forward.act(observation(true)), 3);
  EXPECT_EQ(forward.vetoes(), 1);
  EXPECT_EQ(forward.clone()->act(observation(true)), 3);
  forward.reset();
  EXPECT_EQ(forward.vetoes(), 0);
  RecoveryPolicy turning(std::make_unique<ScriptedPolicy>(std::vector<int>{3}),
                         std::make_unique<ScriptedPolicy>(std::vector<int>{24}), config(1000, 0.3, 1));
  turning.setShield(ActionShield(sc, geometry, 0.25), geometry);
  EXPECT_EQ(turning.act(observation(true)), 3);
  EXPECT_EQ(turning.vetoes(), 0);
}

TEST(Recovery, TheControllerIsTheConfiguredOne) {
  RecoveryConfig c = config(3, 0.3, 2);
  EXPECT_EQ(makeRecoveryController(c, costmap::CostmapConfig{})->name(), "dwa");
  c.controller = RecoveryConfig::Controller::Greedy;
  EXPECT_EQ(makeRecoveryController(c, costmap::CostmapConfig{})->name(), "greedy");
  EXPECT_STREQ(toString(c.controller), "greedy");
}

TEST(Recovery, BadConfigsAndPoliciesAreRejected) {
  EXPECT_THROW(RecoveryPolicy(nullptr, std::make_unique<GreedyGoalPolicy>(), config(3, 0.3, 2)), Error);
  EXPECT_THROW(RecoveryPolicy(std::make_unique<GreedyGoalPolicy>(), nullptr, config(3, 0.3, 2)), Error);
  auto message = [](const RecoveryConfig& c) {
    try {
      c.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(config(0, 0.3, 2)).find("window"), std::string::npos);
  EXPECT_NE(message(config(3, 0.0, 2)).find("progress"), std::string::npos);
  EXPECT_NE(message(config(3, 0.3, 0)).find("steps"), std::string::npos);
  EXPECT_EQ(message(config(3, 0.3, 2)), "");
}

TEST(Recovery, YamlKeysRoundTripAndUnknownKeysAreNamed) {
  const RecoveryConfig c = RecoveryConfig::fromYaml(YAML::Load("{enabled: true, window: 30, progress: 0.5, steps: 10}"));
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.window_steps, 30);
  EXPECT_DOUBLE_EQ(c.progress_m, 0.5);
  EXPECT_EQ(c.fallback_steps, 10);
  EXPECT_EQ(c.controller, RecoveryConfig::Controller::Dwa);
  EXPECT_EQ(RecoveryConfig::fromYaml(YAML::Load("{controller: greedy}")).controller, RecoveryConfig::Controller::Greedy);
  EXPECT_FALSE(RecoveryConfig::fromYaml(YAML::Node()).enabled);
  try {
    RecoveryConfig::fromYaml(YAML::Load("{controller: joystick}"));
    FAIL() << "no error for an unknown controller";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joystick"), std::string::npos);
  }
  try {
    RecoveryConfig::fromYaml(YAML::Load("{enabled: true, windw: 3}"));
    FAIL() << "no error for an unknown key";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("windw"), std::string::npos);
  }
  try {
    RecoveryConfig::fromYaml(YAML::Load("{progress: -1}"));
    FAIL() << "no error for a negative progress";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("progress"), std::string::npos);
  }
  EXPECT_THROW(RecoveryConfig::fromYaml(YAML::Load("{window: many}")), Error);
}

}  // namespace
}  // namespace drqn::nav
