// drqn::Navigator against the closed-loop environment: the same clouds, poses and goal give the
// same costmaps and the same actions.
#include "drqn/nav/deploy/navigator.hpp"

#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/sim/env.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

namespace drqn {
namespace {

namespace fs = std::filesystem;

const std::string kShippedModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";

// A small randomly initialised network (no training needed: the test is about equality).
std::string tinyModel(const std::string& name, rl::NetworkConfig cfg, std::uint64_t seed,
                      const std::string& metadata = "") {
  cfg.convs = {{8, 8, 4}, {16, 4, 2}, {16, 3, 1}};
  if (cfg.lstm_hidden > 0) cfg.lstm_hidden = 32;
  cfg.fc = {32};
  const fs::path path = drqn::test::tempDir() / ("drqn_test_navigator_" + name + ".bin");
  rl::saveModel(rl::Network<float>(cfg, seed), path.string(), metadata);
  return path.string();
}

sim::EnvConfig randomFamily(int level) {
  sim::EnvConfig env;
  env.scenario.family = sim::Family::Random;
  env.scenario.level = level;
  return env;
}

// How the Navigator is steered in these tests: as the model's metadata says, the planner on
// (the model's planner keys, or the defaults), or off.
enum class Steer { Model, On, Off };

struct Episode {
  std::vector<int> actions;
  bool success = false, collision = false;
};

// The environment driven by nav::ModelPolicy: the reference. A model trained with waypoints
// is steered by the environment's true heading (the Navigator's odometry yaw).
// With `recovery`, nav::RecoveryPolicy with the configured fallback acts; `recoveries`
// receives its count of take-overs.
Episode closedLoop(const sim::EnvConfig& cfg, const std::string& model, std::uint64_t seed, int max_steps,
                   bool* steered = nullptr, bool force_steering = false,
                   const nav::RecoveryConfig* recovery = nullptr, int* recoveries = nullptr,
                   const nav::TrackerConfig* tracker = nullptr, int* tracked_steps = nullptr,
                   const nav::ScanConfig* scan = nullptr, const nav::WaypointConfig* planner = nullptr) {
  sim::Env env(cfg);
  std::optional<nav::StartScan> start_scan;
  if (scan) start_scan.emplace(*scan, cfg.robot.period_s);
  nav::ModelPolicy model_policy = nav::ModelPolicy::load(model);
  std::optional<nav::WaypointSteering> steering;
  if (model_policy.info().waypoints.enabled || force_steering)
    steering.emplace(planner ? *planner : model_policy.info().waypoints, cfg.costmap);
  if (steering && tracker) steering->setTracker(*tracker);
  if (tracked_steps) *tracked_steps = 0;
  std::unique_ptr<nav::Policy> owned = std::make_unique<nav::ModelPolicy>(std::move(model_policy));
  if (recovery)
    owned = std::make_unique<nav::RecoveryPolicy>(std::move(owned), nav::makeRecoveryController(*recovery, cfg.costmap),
                                                  *recovery);
  nav::Policy& policy = *owned;
  policy.reset();
  sim::Observation obs = env.reset(seed);
  Episode e;
  for (int k = 0; k < max_steps; ++k) {
    // As nav::ScanPolicy: the start scan turns first, nothing else sees its observations.
    if (const int s = start_scan ? start_scan->step(obs.state[1]) : -1; s >= 0) {
      e.actions.push_back(s);
      obs = env.step(s).observation;
      continue;
    }
    if (steering) {
      const float goal_bearing = obs.state[1];
      steering->sense(env.costmap());
      steering->steer(obs, env.pose().yaw_rad);
      if (steered && obs.state[1] != goal_bearing) *steered = true;
    }
    int a = policy.act(obs);
    // As nav::WaypointPolicy: the tracker drives unless the recovery fallback does.
    if (steering && steering->trackerAction() >= 0 && policy.driver() != nav::Driver::Fallback) {
      a = steering->trackerAction();
      if (tracked_steps) ++*tracked_steps;
    }
    e.actions.push_back(a);
    const sim::StepResult r = env.step(a);
    obs = r.observation;
    if (r.terminated || r.truncated) {
      e.success = r.info.success;
      e.collision = r.info.collision;
      break;
    }
  }
  if (recoveries) *recoveries = recovery ? dynamic_cast<const nav::RecoveryPolicy&>(policy).recoveries() : 0;
  return e;
}

Odometry odometryOf(const sim::Env& env) {
  const sim::Pose2D p = env.pose();
  const sim::Velocity v = env.velocity();
  return {p.x_m, p.y_m, p.yaw_rad, v.v_mps, v.w_radps, env.time()};
}

// The environment driven by the Navigator fed with the environment's camera clouds and poses.
// Checks the costmap image against the environment's at every step.
Episode throughNavigator(const sim::EnvConfig& cfg, const std::string& model, std::uint64_t seed, int max_steps,
                         NavStatus* last_status = nullptr,
                         Steer waypoints = Steer::Model,
                         const nav::RecoveryConfig* recovery = nullptr, int* recovering_steps = nullptr,
                         const nav::TrackerConfig* tracker = nullptr, int* tracking_steps = nullptr,
                         const nav::ScanConfig* scan = nullptr, int* scanning_steps = nullptr,
                         const nav::WaypointConfig* planner = nullptr) {
  sim::Env env(cfg);
  NavigatorConfig nc = NavigatorConfig::fromSensing(cfg, cfg.reward.goal_tolerance_m);
  nav::ControllerConfig& ctl = nc.controller;
  ctl = nav::ModelPolicy::load(model).info().controller;
  if (waypoints == Steer::On) ctl.planner.enabled = true;
  if (waypoints == Steer::Off) ctl.planner.enabled = false;
  if (planner) ctl.planner = *planner;
  if (scan) ctl.scan = *scan;
  if (scanning_steps) *scanning_steps = 0;
  if (recovery) ctl.recovery = *recovery;
  if (tracker) ctl.tracker = *tracker;
  nc.controller_from_model = waypoints == Steer::Model && !planner && !scan && !recovery && !tracker;
  if (recovering_steps) *recovering_steps = 0;
  if (tracking_steps) *tracking_steps = 0;
  Navigator nav(model, nc);
  env.reset(seed);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  Episode e;
  for (int k = 0; k <= max_steps; ++k) {
    const NavResult r = nav.update(env.lastCameraCloud(), odometryOf(env), goal, env.time());
    if (last_status) *last_status = r.diag.status;
    const cv::Mat expected = env.costmap().image();
    EXPECT_EQ(r.diag.costmap.size(), expected.size());
    EXPECT_EQ(cv::countNonZero(r.diag.costmap != expected), 0) << "costmap differs at step " << k;
    if (r.diag.status != NavStatus::Ok || env.episodeOver() || k == max_steps) break;
    EXPECT_EQ(r.diag.q_values.size(), r.diag.scanning ? 0u : 28u);
    if (scanning_steps && r.diag.scanning) ++*scanning_steps;
    EXPECT_EQ(sim::actionVelocity(r.diag.action).v_mps, r.command.v);
    EXPECT_EQ(sim::actionVelocity(r.diag.action).w_radps, r.command.omega);
    e.actions.push_back(r.diag.action);
    if (recovering_steps && r.diag.recovering) ++*recovering_steps;
    if (tracking_steps && r.diag.tracking) ++*tracking_steps;
    EXPECT_FALSE(r.diag.tracking && r.diag.recovering);
    const sim::StepResult s = env.step(r.diag.action);
    e.success = s.info.success;
    e.collision = s.info.collision;
  }
  return e;
}

TEST(Navigator, SameActionsAsTheEnvironmentWithATinyDrqn) {
  const std::string model = tinyModel("drqn", rl::drqnConfig(), 11);
  const sim::EnvConfig cfg = randomFamily(2);
  for (std::uint64_t seed : {3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Episode ref = closedLoop(cfg, model, seed, 60);
    const Episode got = throughNavigator(cfg, model, seed, 60);
    ASSERT_GT(ref.actions.size(), 5u);
    EXPECT_EQ(got.actions, ref.actions);
    EXPECT_EQ(got.success, ref.success);
    EXPECT_EQ(got.collision, ref.collision);
  }
}

// Steered by waypoints (the model's metadata says so): the Navigator plans on its map around the
// goal with the odometry's yaw, like the reference.
TEST(Navigator, SameActionsAsTheEnvironmentWithWaypoints) {
  nav::WaypointConfig w;
  w.enabled = true;
  const std::string model = tinyModel("drqn_waypoints", rl::drqnConfig(), 13, nav::waypointMetadata(w));
  ASSERT_TRUE(nav::ModelPolicy::load(model).info().waypoints.enabled);
  const sim::EnvConfig cfg = randomFamily(4);
  bool steered = false;
  for (std::uint64_t seed : {3u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Episode ref = closedLoop(cfg, model, seed, 60, &steered);
    const Episode got = throughNavigator(cfg, model, seed, 60);
    ASSERT_GT(ref.actions.size(), 5u);
    EXPECT_EQ(got.actions, ref.actions);
  }
  EXPECT_TRUE(steered) << "no waypoint differed from the goal: the test would not notice a missing steering";
  // The same weights without the metadata: `waypoints: off` drives the steered model toward the
  // goal itself, `waypoints: on` steers the plain one.
  const std::string plain = tinyModel("drqn_plain", rl::drqnConfig(), 13);
  bool differs = false;
  for (std::uint64_t seed : {3u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Episode unsteered = closedLoop(cfg, plain, seed, 60);
    const Episode forced = closedLoop(cfg, plain, seed, 60, nullptr, /*force_steering=*/true);
    differs = differs || forced.actions != unsteered.actions;
    EXPECT_EQ(throughNavigator(cfg, model, seed, 60, nullptr, Steer::Off).actions,
              unsteered.actions);
    EXPECT_EQ(throughNavigator(cfg, plain, seed, 60, nullptr, Steer::On).actions, forced.actions);
  }
  EXPECT_TRUE(differs) << "steering changed no action";
}

// With recovery on, the Navigator hands the wheel to the fallback controller (DWA, then the
// straight-to-goal one) on the same steps as nav::RecoveryPolicy in the closed loop (an
// untrained network stalls often).
TEST(Navigator, SameActionsAsTheEnvironmentWithRecovery) {
  const std::string model = tinyModel("drqn_recovery", rl::drqnConfig(), 17);
  const sim::EnvConfig cfg = randomFamily(4);
  nav::RecoveryConfig rc;
  rc.enabled = true;
  rc.window_steps = 10;
  rc.fallback_steps = 5;
  int total = 0, total_steps = 0;
  bool differs = false;
  for (std::uint64_t seed : {3u, 6u}) {
    rc.controller = seed == 3u ? nav::RecoveryConfig::Controller::Dwa : nav::RecoveryConfig::Controller::Greedy;
    SCOPED_TRACE("seed " + std::to_string(seed) + ", controller " + nav::toString(rc.controller));
    int recoveries = 0, recovering_steps = 0;
    const Episode ref = closedLoop(cfg, model, seed, 80, nullptr, false, &rc, &recoveries);
    const Episode got = throughNavigator(cfg, model, seed, 80, nullptr, Steer::Model, &rc,
                                         &recovering_steps);
    ASSERT_GT(ref.actions.size(), 5u);
    EXPECT_EQ(got.actions, ref.actions);
    EXPECT_EQ(got.success, ref.success);
    differs = differs || closedLoop(cfg, model, seed, 80).actions != ref.actions;
    total += recoveries;
    total_steps += recovering_steps;
  }
  EXPECT_GT(total, 0) << "no stall: the test would not notice a missing recovery";
  EXPECT_GT(total_steps, 0) << "the Navigator never reported recovering";
  EXPECT_TRUE(differs) << "recovery changed no action";
}

// With the passage tracker on (and recovery), the Navigator drives with the tracker on the same
// steps as nav::WaypointPolicy's rule in the closed loop, in office-like rooms (the row of desks
// keeps the path near obstacles).
TEST(Navigator, SameActionsAsTheEnvironmentWithThePassageTracker) {
  const std::string model = tinyModel("drqn_tracker", rl::drqnConfig(), 19);
  sim::EnvConfig cfg = randomFamily(0);
  cfg.scenario.family = sim::Family::Office;
  nav::RecoveryConfig rc;
  rc.enabled = true;
  nav::TrackerConfig tc;
  tc.enabled = true;
  int tracked = 0, tracking = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    int ref_steps = 0, got_steps = 0;
    const Episode ref = closedLoop(cfg, model, seed, 80, nullptr, true, &rc, nullptr, &tc, &ref_steps);
    const Episode got = throughNavigator(cfg, model, seed, 80, nullptr, Steer::On, &rc, nullptr,
                                         &tc, &got_steps);
    ASSERT_GT(ref.actions.size(), 5u);
    EXPECT_EQ(got.actions, ref.actions);
    EXPECT_EQ(got_steps, ref_steps);
    tracked += ref_steps;
    tracking += got_steps;
  }
  EXPECT_GT(tracked, 0) << "the tracker never drove: the test would not notice a missing tracker";
  // Without the planner: an error naming the key.
  NavigatorConfig nc;
  nc.controller_from_model = false;
  nc.controller.tracker.enabled = true;
  try {
    nc.validate();
    FAIL() << "no error";
  } catch (const NavigatorError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.enabled"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NavigatorConfig::fromYaml(YAML::Load("{controller: {tracker: {speed: 0.5}}}")), NavigatorError);
  EXPECT_TRUE(NavigatorConfig::fromYaml(YAML::Load("{controller: {planner: {enabled: true}, tracker: {enabled: true, horizon: 1.5}}}"))
                  .controller.tracker.enabled);
}

// With the start scan (and the planner, the tracker and recovery), the Navigator turns on the
// same first steps as nav::ScanPolicy and then drives as the closed loop does.
TEST(Navigator, SameActionsAsTheEnvironmentWithTheStartScan) {
  const std::string model = tinyModel("drqn_scan", rl::drqnConfig(), 23);
  sim::EnvConfig cfg = randomFamily(0);
  cfg.scenario.family = sim::Family::Office;
  nav::RecoveryConfig rc;
  rc.enabled = true;
  nav::TrackerConfig tc;
  tc.enabled = true;
  nav::ScanConfig sc;
  sc.enabled = true;
  for (std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Episode ref = closedLoop(cfg, model, seed, 90, nullptr, true, &rc, nullptr, &tc, nullptr, &sc);
    int scanning = 0;
    const Episode got = throughNavigator(cfg, model, seed, 90, nullptr, Steer::On, &rc, nullptr,
                                         &tc, nullptr, &sc, &scanning);
    ASSERT_GT(ref.actions.size(), 40u);
    EXPECT_EQ(got.actions, ref.actions);
    sim::Env env(cfg);
    const float bearing = env.reset(seed).state[1];
    nav::StartScan expected(sc, cfg.robot.period_s);
    expected.step(bearing);
    EXPECT_EQ(scanning, expected.steps());
    EXPECT_GE(scanning, 35);
    const int turn = bearing >= 0 ? 6 : 0;
    for (int k = 0; k < scanning; ++k) EXPECT_EQ(got.actions[static_cast<std::size_t>(k)], turn) << "step " << k;
    EXPECT_NE(got.actions, closedLoop(cfg, model, seed, 90, nullptr, true, &rc, nullptr, &tc).actions);
  }
  // The keys, their errors and the YAML round trip.
  EXPECT_THROW(NavigatorConfig::fromYaml(YAML::Load("{controller: {scan: {turn: -5}}}")), NavigatorError);
  EXPECT_THROW(NavigatorConfig::fromYaml(YAML::Load("{controller: {scan: {turns: 5}}}")), NavigatorError);
  NavigatorConfig nc = NavigatorConfig::fromYaml(YAML::Load("{controller: {scan: {enabled: true, turn: 270}}}"));
  EXPECT_TRUE(nc.controller.scan.enabled);
  EXPECT_DOUBLE_EQ(nc.controller.scan.turn_deg, 270.0);
  const NavigatorConfig back = NavigatorConfig::fromYaml(YAML::Load(nc.toYaml()));
  EXPECT_TRUE(back.controller.scan.enabled);
  EXPECT_DOUBLE_EQ(back.controller.scan.turn_deg, 270.0);
}

// The hybrid preset's planner settings (the fine episode map, inflation 0.225 m, unknown cost 1,
// clearance cost 4; tracker clearance 0.55 m; the camera pitched 5 degrees down) through the
// Navigator's `planner` keys and camera mount: the same actions as the closed loop.
TEST(Navigator, SameActionsAsTheEnvironmentWithTheFinePlanner) {
  const std::string model = tinyModel("drqn_fine", rl::drqnConfig(), 29);
  sim::EnvConfig cfg = randomFamily(0);
  cfg.scenario.family = sim::Family::Coffee;
  cfg.camera.mount.pitch_rad = 5.0 * 3.14159265358979323846 / 180.0;
  nav::RecoveryConfig rc;
  rc.enabled = true;
  nav::TrackerConfig tc;
  tc.enabled = true;
  tc.clearance_m = 0.55;
  nav::ScanConfig sc;
  sc.enabled = true;
  nav::WaypointConfig wc;
  wc.enabled = true;
  wc.fine = true;
  wc.inflation_m = 0.225;
  wc.unknown_cost = 1.0;
  wc.clearance_cost = 4.0;
  wc.start_shadow_m = 0.8;
  wc.unknown_edge_m = 0.15;
  for (std::uint64_t seed : {3u, 5u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    int ref_tracked = 0;
    const Episode ref = closedLoop(cfg, model, seed, 120, nullptr, true, &rc, nullptr, &tc, &ref_tracked, &sc, &wc);
    const Episode got = throughNavigator(cfg, model, seed, 120, nullptr, Steer::On, &rc, nullptr,
                                         &tc, nullptr, &sc, nullptr, &wc);
    ASSERT_GT(ref.actions.size(), 60u);
    EXPECT_GT(ref_tracked, 0);
    EXPECT_EQ(got.actions, ref.actions);
    EXPECT_NE(got.actions, closedLoop(cfg, model, seed, 120, nullptr, true, &rc, nullptr, &tc, nullptr, &sc).actions)
        << "the coarse map drives otherwise";
  }
  // The preset by name, its errors and the YAML round trip; the keys that moved into the controller.
  const NavigatorConfig nc = NavigatorConfig::fromYaml(YAML::Load("{controller: hybrid}"));
  EXPECT_FALSE(nc.controller_from_model);
  EXPECT_EQ(nc.controller.toYaml(), nav::ControllerConfig::load("hybrid").toYaml());
  const NavigatorConfig back = NavigatorConfig::fromYaml(YAML::Load(nc.toYaml()));
  EXPECT_EQ(back.controller.toYaml(), nc.controller.toYaml());
  EXPECT_TRUE(NavigatorConfig::fromYaml(YAML::Load(NavigatorConfig{}.toYaml())).controller_from_model);
  auto message = [](const char* yaml) {
    try {
      NavigatorConfig::fromYaml(YAML::Load(yaml));
    } catch (const NavigatorError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{controller: {planner: {inflation: -1}}}").find("inflation"), std::string::npos);
  EXPECT_NE(message("{controller: {planner: {finer: true}}}").find("unknown key 'finer'"), std::string::npos);
  EXPECT_NE(message("{controller: hybird}").find("preset 'hybird' does not exist"), std::string::npos);
  EXPECT_NE(message("{planner: {fine: true}}").find("part of the controller"), std::string::npos);
  EXPECT_NE(message("{waypoints: on}").find("part of the controller"), std::string::npos);
  EXPECT_NE(message("{controller: {recovery: {enabled: true, shield: true}}}").find("recovery.shield"), std::string::npos);
}

// The hybrid preset (data/controllers/hybrid.yaml) through the Navigator's `controller` key with
// the default sensing: the same actions as drqn-eval's closed loop, the stack that
// nav::buildStack composes from the same preset, on coffee-like rooms.
TEST(Navigator, HybridPresetGivesTheActionsOfTheEvaluationStack) {
  const std::string model = tinyModel("drqn_hybrid", rl::drqnConfig(), 31);
  sim::EnvConfig cfg = randomFamily(0);
  cfg.scenario.family = sim::Family::Coffee;
  const nav::ControllerConfig hybrid = nav::ControllerConfig::load("hybrid");
  NavigatorConfig nc = NavigatorConfig::fromSensing(cfg, cfg.reward.goal_tolerance_m);
  nc.controller_from_model = false;
  nc.controller = hybrid;
  for (std::uint64_t seed : {3u, 5u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    // drqn-eval's closed loop: the stack around the model, sensing each step's costmap.
    auto stack = nav::buildStack(std::make_unique<nav::ModelPolicy>(nav::ModelPolicy::load(model)), hybrid, cfg,
                                 nav::DwaConfig{});
    sim::Env env(cfg);
    sim::Observation obs = env.reset(seed);
    stack->reset();
    std::vector<int> ref;
    for (int k = 0; k < 120; ++k) {
      stack->sense(env.costmap());
      const int a = stack->act(obs);
      ref.push_back(a);
      const sim::StepResult r = env.step(a);
      obs = r.observation;
      if (r.terminated || r.truncated) break;
    }
    // The Navigator on the same clouds and poses.
    sim::Env env2(cfg);
    env2.reset(seed);
    Navigator nav(model, nc);
    const Goal goal{env2.scenario().goal_x_m, env2.scenario().goal_y_m};
    std::vector<int> got;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      const NavResult r = nav.update(env2.lastCameraCloud(), odometryOf(env2), goal, env2.time());
      ASSERT_EQ(r.diag.status, NavStatus::Ok) << r.diag.message;
      got.push_back(r.diag.action);
      const sim::StepResult s = env2.step(r.diag.action);
      if (s.terminated || s.truncated) break;
    }
    ASSERT_GT(ref.size(), 60u);
    EXPECT_EQ(got, ref);
  }
}

TEST(Navigator, SameActionsAsTheEnvironmentWithA3FrameDqn) {
  const std::string model = tinyModel("dqn3", rl::dqnConfig(3), 12);
  const sim::EnvConfig cfg = randomFamily(1);
  const Episode ref = closedLoop(cfg, model, 5, 40);
  const Episode got = throughNavigator(cfg, model, 5, 40);
  ASSERT_GT(ref.actions.size(), 5u);
  EXPECT_EQ(got.actions, ref.actions);
}

// The shipped model on the evaluation level: the first seed on which the environment reaches
// the goal, then the Navigator on the same seed. (Searched, so that a retrained model still
// finds one.)
TEST(Navigator, ShippedModelReachesTheGoalLikeTheEnvironment) {
  ASSERT_TRUE(fs::exists(kShippedModel)) << kShippedModel;
  sim::EnvConfig cfg = randomFamily(0);
  cfg.scenario.level = cfg.scenario.random.finalLevel();
  std::uint64_t seed = 0;
  Episode ref;
  for (; seed < 30; ++seed) {
    ref = closedLoop(cfg, kShippedModel, seed, cfg.max_steps);
    if (ref.success) break;
  }
  ASSERT_TRUE(ref.success) << "no success in 30 seeds";
  NavStatus last = NavStatus::Ok;
  const Episode got = throughNavigator(cfg, kShippedModel, seed, cfg.max_steps, &last);
  EXPECT_EQ(got.actions, ref.actions) << "seed " << seed;
  EXPECT_TRUE(got.success);
  // The update at the final pose: the Navigator itself says the goal is reached.
  EXPECT_EQ(last, NavStatus::GoalReached);
}

}  // namespace
}  // namespace drqn
