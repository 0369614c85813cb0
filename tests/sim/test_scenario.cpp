/// @file test_scenario.cpp  Generators (seeded, solvable, curriculum), YAML round trip and
/// error messages naming file, line and field.
#include "drqn/sim/scenario.hpp"
#include "test_helpers.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace drqn::sim;

namespace {
std::string errorOf(const std::string& yaml, const std::string& name = "bad.yaml") {
  try {
    parseScenario(yaml, name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
const char* kHeader =
    "format: drqn-scenario/1\n"   // line 1
    "arena: {size: [6, 6]}\n"     // line 2
    "start: {x: 0, y: 0}\n"       // line 3
    "goal: {x: 2, y: 0}\n";       // line 4

double segmentDistance(const Scenario& s, double x, double y) {
  const double dx = s.goal_x_m - s.start_x_m, dy = s.goal_y_m - s.start_y_m;
  const double f = std::clamp(((x - s.start_x_m) * dx + (y - s.start_y_m) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(s.start_x_m + f * dx - x, s.start_y_m + f * dy - y);
}
}  // namespace

TEST(ScenarioYaml, RoundTripIsExact) {
  for (Family f : {Family::Random, Family::Office, Family::Coffee}) {
    for (std::uint64_t seed : {0ull, 1ull, 17ull}) {
      const Scenario s = generate(f, seed, 4);
      const Scenario back = parseScenario(toYaml(s));
      EXPECT_TRUE(back == s) << toString(f) << " seed " << seed << "\n" << toYaml(s);
      EXPECT_EQ(toYaml(back), toYaml(s));
    }
  }
  Scenario m = test::emptyArena(6.0);
  m.obstacles.push_back(test::cylinderAt(1.0, 1.0, 0.2, 1.0));
  m.obstacles.back().motion.waypoints = {{2.0, 1.0}, {2.0, 2.0}};
  m.obstacles.back().motion.speed_mps = 0.3;
  m.obstacles.push_back(test::boxAt(-1.0, 1.0, 0.3, 0.2, 0.1, 0.9));
  m.obstacles.back().yaw_deg = 12.5;
  m.name = "quote \" and \\ backslash";
  m.start_yaw_deg = 1.0 / 3.0;  // not short in decimal: needs 17 digits
  EXPECT_TRUE(parseScenario(toYaml(m)) == m) << toYaml(m);
}

TEST(ScenarioYaml, SaveAndLoadFile) {
  const Scenario s = generateOffice(3);
  const std::string path = (drqn::test::tempDir() / "test_sim_office3.yaml").string();
  saveScenario(path, s);
  EXPECT_TRUE(loadScenario(path) == s);
  EXPECT_THROW(loadScenario(path + ".missing"), Error);
}

TEST(ScenarioYaml, UnknownTypeNamesFileLineAndField) {
  const std::string msg = errorOf(std::string(kHeader) + "obstacles:\n  - {type: sofa, center: [1, 1], size: [1, 1]}\n");
  EXPECT_NE(msg.find("bad.yaml:6:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("obstacles[0].type"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sofa"), std::string::npos) << msg;
}

TEST(ScenarioYaml, DuplicatedKeyNamesFileLineAndKey) {
  EXPECT_EQ(errorOf(std::string(kHeader) + "goal: {x: 3, y: 0}\n"), "bad.yaml:5: duplicate key 'goal' (first on line 4)");
  EXPECT_EQ(errorOf(std::string(kHeader) + "obstacles:\n  - {type: box, x: 1, y: 1, x: 2, size: [1, 1, 1]}\n"),
            "bad.yaml:6: duplicate key 'x' (first on line 6)");
}

TEST(ScenarioYaml, AMovingObstacleOutOfRangeNamesFileLineAndField) {
  const std::string moving = std::string(kHeader) + "obstacles:\n  - {type: cylinder, center: [1, 1], radius: 0.2, height: 1,\n"
                             "     motion: {speed: ";
  EXPECT_EQ(errorOf(moving + "1e30, waypoints: [[1, 2]]}}\n"),
            "bad.yaml:7: field 'obstacles[0].motion.speed': faster than 5 m/s (value 1e+30)");
  EXPECT_EQ(errorOf(moving + "0.5, waypoints: [[1, 2], [9, 0]]}}\n"),
            "bad.yaml:7: field 'obstacles[0].motion.waypoints': waypoint (9, 0) outside the arena");
  EXPECT_EQ(errorOf(moving + "0.5, waypoints: [[1, 2], [-2, 0]]}}\n"), "");
}

TEST(ScenarioYaml, NegativeSizeNamesFileLineAndField) {
  const std::string msg = errorOf(std::string(kHeader) +
                                  "obstacles:\n"
                                  "  - {type: box, center: [1, 1], size: [0.5, 0.5], height: 1}\n"
                                  "  - type: desk\n"
                                  "    center: [-1, 1]\n"
                                  "    size: [1.2, -0.7]\n");
  EXPECT_NE(msg.find("bad.yaml:9:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("obstacles[1].size"), std::string::npos) << msg;
  EXPECT_NE(msg.find("negative"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-0.7"), std::string::npos) << msg;
}

TEST(ScenarioYaml, MissingGoalNamesFileAndField) {
  const std::string msg = errorOf("format: drqn-scenario/1\nstart: {x: 0, y: 0}\nobstacles: []\n", "nogoal.yaml");
  EXPECT_NE(msg.find("nogoal.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("field 'goal'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
  const std::string msg2 = errorOf("start: {x: 0, y: 0}\ngoal: {x: 1}\n", "g.yaml");
  EXPECT_NE(msg2.find("g.yaml:2:"), std::string::npos) << msg2;
  EXPECT_NE(msg2.find("goal.y"), std::string::npos) << msg2;
}

TEST(ScenarioYaml, StartInsideObstacleNamesFileLineAndField) {
  const std::string msg = errorOf(std::string(kHeader) + "obstacles:\n  - {type: cylinder, center: [0.3, 0], radius: 0.2, height: 1}\n");
  EXPECT_NE(msg.find("bad.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("field 'start'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("obstacles[0]"), std::string::npos) << msg;
  // A table top over the start counts too (3D collision), even with its foot 0.45 m away.
  const std::string msg2 = errorOf(std::string(kHeader) + "obstacles:\n  - {type: round_table, center: [0.45, 0], radius: 0.5}\n");
  EXPECT_NE(msg2.find("field 'start'"), std::string::npos) << msg2;
}

TEST(ScenarioYaml, OtherMalformedInput) {
  EXPECT_NE(errorOf(std::string(kHeader) + "colour: red\n").find("bad.yaml:5:"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kHeader) + "obstacles:\n  - {type: box, center: [1, x], size: [1, 1], height: 1}\n")
                .find("obstacles[0].center"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kHeader) + "obstacles:\n  - {type: box, center: [1, 1], size: [1, 1]}\n")
                .find("obstacles[0].height"),
            std::string::npos);
  EXPECT_NE(errorOf("start: {x: 0, y: 0\n").find("syntax"), std::string::npos);
  EXPECT_NE(errorOf("format: drqn-scenario/1\narena: {size: [6, 6]}\nstart: {x: 9, y: 0}\ngoal: {x: 1, y: 0}\n")
                .find("outside the arena"),
            std::string::npos);
}

TEST(ScenarioGenerators, SeededAndDifferentAcrossSeeds) {
  for (Family f : {Family::Random, Family::Office, Family::Coffee}) {
    EXPECT_TRUE(generate(f, 5, 3) == generate(f, 5, 3)) << toString(f);
    EXPECT_FALSE(generate(f, 5, 3) == generate(f, 6, 3)) << toString(f);
  }
}

TEST(ScenarioGenerators, CurriculumLevelsGrow) {
  const RandomScenarioConfig cfg;
  for (int level = 0; level <= cfg.finalLevel(); ++level) {
    const CurriculumLevel& L = cfg.levels[static_cast<std::size_t>(level)];
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const Scenario s = generateRandom(seed, level, cfg);
      EXPECT_EQ(static_cast<int>(s.obstacles.size()), L.num_obstacles);
      EXPECT_GE(s.startGoalDistance(), L.min_goal_distance_m - 1e-3);
      EXPECT_LE(s.startGoalDistance(), L.max_goal_distance_m + 2e-3);
      EXPECT_TRUE(isSolvable(s)) << "seed " << seed << " level " << level;
      EXPECT_NO_THROW(validate(s));
    }
  }
}

TEST(ScenarioGenerators, FinalLevelIsNoEasierThanThePaper) {
  const RandomScenarioConfig cfg;
  int total = 0, three_d = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Scenario s = generateRandom(seed, cfg.finalLevel(), cfg);
    EXPECT_GE(s.startGoalDistance(), 3.0 - 1e-3);
    int near_path = 0;
    for (const ObstacleSpec& o : s.obstacles) {
      ++total;
      three_d += o.is3d();
      if (segmentDistance(s, o.x_m, o.y_m) < 0.7) ++near_path;
    }
    EXPECT_GE(near_path, 3) << "seed " << seed;
  }
  EXPECT_GT(static_cast<double>(three_d) / total, 0.45);
}

TEST(ScenarioGenerators, OfficePathMustUseThePassage) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Scenario s = generateOffice(seed);
    ASSERT_TRUE(isSolvable(s)) << "seed " << seed;
    EXPECT_GE(s.startGoalDistance(), 3.0);
    // Find the passage: the widest gap between consecutive desks of the divider row.
    std::vector<const ObstacleSpec*> row;
    for (const ObstacleSpec& o : s.obstacles) {
      if (o.type == ObstacleType::Desk && o.y_m == s.obstacles[0].y_m) row.push_back(&o);
    }
    std::sort(row.begin(), row.end(), [](auto a, auto b) { return a->x_m < b->x_m; });
    double widest = 0.0, gap_x = 0.0;
    for (std::size_t k = 1; k < row.size(); ++k) {
      const double gap = (row[k]->x_m - 0.5 * row[k]->size_x_m) - (row[k - 1]->x_m + 0.5 * row[k - 1]->size_x_m);
      if (gap > widest) {
        widest = gap;
        gap_x = 0.5 * (row[k]->x_m - 0.5 * row[k]->size_x_m + row[k - 1]->x_m + 0.5 * row[k - 1]->size_x_m);
      }
    }
    EXPECT_GE(widest, 0.70 - 1e-3);
    EXPECT_LE(widest, 0.85 + 1e-3);
    // Start and goal on opposite sides of the row.
    EXPECT_LT((s.start_y_m - row[0]->y_m) * (s.goal_y_m - row[0]->y_m), 0.0);
    // Closing the passage makes the scenario unsolvable.
    ObstacleSpec plug = test::boxAt(gap_x, row[0]->y_m, widest, 0.3, 1.0);
    s.obstacles.push_back(plug);
    EXPECT_FALSE(isSolvable(s)) << "seed " << seed;
  }
}

TEST(ScenarioGenerators, CoffeeHasRoundTablesAndChairs) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Scenario s = generateCoffee(seed);
    int tables = 0, chairs = 0;
    for (const ObstacleSpec& o : s.obstacles) {
      tables += o.type == ObstacleType::RoundTable;
      chairs += o.type == ObstacleType::RoundChair;
    }
    EXPECT_GE(tables, 4);
    EXPECT_GE(chairs, tables);
    EXPECT_GE(s.startGoalDistance(), 3.0);
    EXPECT_TRUE(isSolvable(s));
  }
}

TEST(ScenarioSolvability, WallAcrossTheArenaBlocks) {
  Scenario s = test::emptyArena(6.0);
  s.start_x_m = -2.0;
  s.goal_x_m = 2.0;
  s.goal_y_m = 0.0;
  EXPECT_TRUE(isSolvable(s));
  s.obstacles.push_back(test::boxAt(0.0, 0.0, 0.2, 6.0, 1.0));
  EXPECT_FALSE(isSolvable(s));
  // Two walls leaving a gap of 0.55 m: wider than the robot (0.5) but narrower than robot +
  // 2 x 0.05 m margin; then 0.70 m.
  s.obstacles[0] = test::boxAt(0.0, -1.6375, 0.2, 2.725, 1.0);
  s.obstacles.push_back(test::boxAt(0.0, 1.6375, 0.2, 2.725, 1.0));
  EXPECT_FALSE(isSolvable(s));
  s.obstacles[0] = test::boxAt(0.0, -1.675, 0.2, 2.65, 1.0);
  s.obstacles[1] = test::boxAt(0.0, 1.675, 0.2, 2.65, 1.0);
  EXPECT_TRUE(isSolvable(s));
  // A 2 m gap closed by a table top (only its foot touches the floor).
  s.obstacles[0] = test::boxAt(0.0, -2.0, 0.2, 2.0, 1.0);
  s.obstacles[1] = test::boxAt(0.0, 2.0, 0.2, 2.0, 1.0);
  EXPECT_TRUE(isSolvable(s));
  s.obstacles.push_back(test::roundTableAt(0.0, 0.0, 1.0, 0.75));
  EXPECT_FALSE(isSolvable(s));
}
