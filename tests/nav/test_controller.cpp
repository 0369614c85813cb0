// The controller schema (docs/controller.md): presets, --set, errors naming file, line and key,
// the metadata round trip, the key table against the docs, and the stack buildStack composes.
#include "drqn/nav/control/controller.hpp"

#include "drqn/nav/control/dwa.hpp"
#include "drqn/core/keys.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/sim/env.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

namespace drqn::nav {
namespace {

namespace fs = std::filesystem;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Controller, NonePresetIsTheDefaultAndHybridIsTheMainJob) {
  const ControllerConfig none = ControllerConfig::load("none");
  EXPECT_FALSE(none.any());
  EXPECT_EQ(none.toYaml(), ControllerConfig{}.toYaml());
  const ControllerConfig h = ControllerConfig::load("hybrid");
  EXPECT_TRUE(h.planner.enabled);
  EXPECT_TRUE(h.planner.fine);
  EXPECT_DOUBLE_EQ(h.planner.inflation_m, 0.225);
  EXPECT_DOUBLE_EQ(h.planner.clearance_cost, 4.0);
  EXPECT_DOUBLE_EQ(h.planner.unknown_cost, 1.0);
  EXPECT_DOUBLE_EQ(h.planner.start_shadow_m, 0.8);
  EXPECT_DOUBLE_EQ(h.planner.unknown_edge_m, 0.15);
  EXPECT_TRUE(h.tracker.enabled);
  EXPECT_DOUBLE_EQ(h.tracker.clearance_m, 0.55);
  EXPECT_TRUE(h.recovery.enabled);
  EXPECT_EQ(h.recovery.controller, RecoveryConfig::Controller::Dwa);
  EXPECT_TRUE(h.scan.enabled);
  EXPECT_FALSE(h.shield.enabled);
  const auto names = ControllerConfig::presets();
  EXPECT_NE(std::find(names.begin(), names.end(), "none"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "hybrid"), names.end());
}

TEST(Controller, EveryPresetFileLoadsAndEqualsTheBuiltIn) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(DRQN_SOURCE_DIR) / "data" / "controllers")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const ControllerConfig from_file = ControllerConfig::load(entry.path().string());
    EXPECT_EQ(from_file.toYaml(), ControllerConfig::load(entry.path().stem().string()).toYaml());
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(Controller, SetOverridesOneKeyAndNamesBadOnes) {
  ControllerConfig c = ControllerConfig::load("hybrid");
  c.set("planner.inflation=0.25");
  EXPECT_DOUBLE_EQ(c.planner.inflation_m, 0.25);
  c.set("controller.tracker.speed=0.4");
  EXPECT_DOUBLE_EQ(c.tracker.speed_mps, 0.4);
  c.set("recovery.controller=greedy");
  EXPECT_EQ(c.recovery.controller, RecoveryConfig::Controller::Greedy);
  c.set("scan.enabled=false");
  EXPECT_FALSE(c.scan.enabled);
  const ControllerConfig before = c;
  EXPECT_NE(errorOf([&] { c.set("planner.inflatoin=0.3"); }).find("unknown key 'inflatoin'"), std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("planer.inflation=0.3"); }).find("unknown section 'planer'"), std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("planner.inflation=wide"); }).find("planner.inflation: bad value 'wide'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("recovery.controller=joystick"); }).find("expected one of dwa, greedy"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("recovery.window=2.5"); }).find("recovery.window: bad value '2.5'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("scan.turn=900"); }).find("turn = 900"), std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("planner=1"); }).find("give section.key"), std::string::npos);
  EXPECT_NE(errorOf([&] { c.set("inflation"); }).find("expected section.key=value"), std::string::npos);
  EXPECT_EQ(c.toYaml(), before.toYaml());  // a refused --set changes nothing
  ControllerConfig alone;
  EXPECT_NE(errorOf([&] { alone.set("tracker.enabled=true"); }).find("tracker.enabled needs planner.enabled"),
            std::string::npos);
}

TEST(Controller, FileErrorsNameTheFileTheLineAndTheKey) {
  const fs::path dir = drqn::test::tempDir() / "drqn-test-controller";
  fs::create_directories(dir);
  const fs::path f = dir / "bad.yaml";
  std::ofstream(f) << "controller:\n  planner:\n    enabled: true\n    inflaton: 0.3\n";
  const std::string e = errorOf([&] { ControllerConfig::load(f.string()); });
  EXPECT_NE(e.find(f.string()), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'inflaton'"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  std::ofstream(f) << "controller:\n  scan: {turn: 30}\nplanner: {}\n";
  const std::string e2 = errorOf([&] { ControllerConfig::load(f.string()); });
  EXPECT_NE(e2.find("unknown key 'planner'"), std::string::npos) << e2;
  EXPECT_NE(e2.find("line 3"), std::string::npos) << e2;
  EXPECT_NE(errorOf([&] { ControllerConfig::load((dir / "missing.yaml").string()); }).find("no such file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { ControllerConfig::load(dir.string() + "/"); }).find("is a directory"), std::string::npos);
  EXPECT_NE(errorOf([&] { ControllerConfig::load("hybird"); }).find("preset 'hybird' does not exist"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(Controller, MetadataRoundTripsEveryKey) {
  ControllerConfig c = ControllerConfig::load("hybrid");
  c.set("planner.inflation=0.2375");
  c.set("shield.enabled=true");
  c.set("shield.margin=0.1");
  const ControllerConfig back = ControllerConfig::fromMetadata("agent=dqn\n" + c.toMetadata());
  EXPECT_EQ(back.toYaml(), c.toYaml());
  // An older file: its waypoints and tracker keys.
  const ControllerConfig old = ControllerConfig::fromMetadata(
      "agent=dqn\nwaypoints=1\nwaypoints.memory=1\nwaypoints.inflation=0.2\nwaypoints.clearance=0.3\n"
      "waypoints.clearance_cost=2\nwaypoints.unknown_cost=0.3\nwaypoints.blocked_cost=50\nwaypoints.lookahead=1\n"
      "waypoints.world_size=20\ntracker=1\ntracker.clearance=0.5\ntracker.horizon=2\ntracker.lookahead=0.3\n"
      "tracker.turn=20\ntracker.speed=0.6\n");
  EXPECT_TRUE(old.planner.enabled);
  EXPECT_TRUE(old.tracker.enabled);
  EXPECT_FALSE(old.recovery.enabled);
  EXPECT_FALSE(ControllerConfig::fromMetadata("agent=dqn\n").any());
}

TEST(Controller, KeyTableMatchesTheDocs) {
  std::ifstream in(fs::path(DRQN_SOURCE_DIR) / "docs" / "controller.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const auto rows = ControllerConfig::keyTable();
  EXPECT_EQ(rows.size(), 29u);
  for (const auto& row : rows) {
    const std::string cell = "| `" + row[0] + "` | " + row[1] + " |";
    EXPECT_NE(doc.str().find(cell), std::string::npos) << "docs/controller.md lacks the row " << cell;
  }
}

TEST(Controller, BuildStackComposesTheEnabledParts) {
  sim::EnvConfig env;
  auto inner = [] { return std::make_unique<GreedyGoalPolicy>(); };
  EXPECT_EQ(buildStack(inner(), ControllerConfig{}, env, {})->name(), "greedy");
  EXPECT_EQ(buildStack(inner(), ControllerConfig::load("hybrid"), env, {})->name(),
            "greedy+recovery+waypoints+scan");
  ControllerConfig c;
  c.set("recovery.enabled=true");
  EXPECT_EQ(buildStack(inner(), c, env, {})->name(), "greedy+recovery");
  c.set("shield.enabled=true");
  EXPECT_NE(errorOf([&] { buildStack(inner(), c, env, {}); }).find("shield.enabled needs the model policy"),
            std::string::npos);
}

TEST(Keys, AssignAndMergeBuildYamlTrees) {
  YAML::Node root(YAML::NodeType::Map);
  core::keys::assign(root, "camera.mount.pitch", "5");
  core::keys::assign(root, "noise.enabled", "false");
  EXPECT_EQ(root["camera"]["mount"]["pitch"].as<double>(), 5.0);
  EXPECT_FALSE(root["noise"]["enabled"].as<bool>());
  const YAML::Node base = YAML::Load("{camera: {width: 160, mount: {pitch: 15, z: 0.6}}, max_steps: 100}");
  const YAML::Node merged = core::keys::merge(base, root);
  EXPECT_EQ(merged["camera"]["width"].as<int>(), 160);
  EXPECT_EQ(merged["camera"]["mount"]["pitch"].as<double>(), 5.0);
  EXPECT_EQ(merged["camera"]["mount"]["z"].as<double>(), 0.6);
  EXPECT_EQ(merged["max_steps"].as<int>(), 100);
  EXPECT_EQ(base["camera"]["mount"]["pitch"].as<double>(), 15.0);  // the inputs are unchanged
  YAML::Node scalar(YAML::NodeType::Map);
  core::keys::assign(scalar, "a", "1");
  EXPECT_THROW(core::keys::assign(scalar, "a.b", "2"), core::keys::KeyError);
  EXPECT_THROW(core::keys::assign(scalar, "a..b", "2"), core::keys::KeyError);
  EXPECT_EQ(core::keys::formatNumber(0.225), "0.225");
  EXPECT_EQ(core::keys::formatNumber(0.1 + 0.2), "0.30000000000000004");
}

}  // namespace
}  // namespace drqn::nav
