/// @file scenario.hpp  Scenario descriptions (arena, obstacles, start, goal), the three
/// seeded generators (random with curriculum levels, office-like, coffee-like), the
/// solvability check and YAML I/O. Schema: docs/scenario-format.md.
#pragma once

#include "drqn/sim/types.hpp"
#include "drqn/sim/world.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace drqn::sim {

/// Kinds of obstacle. Furniture kinds expand to several primitives (see primitivesOf()).
enum class ObstacleType {
  Box,         ///< solid box: size_x, size_y, height, optional z (bottom), yaw
  Cylinder,    ///< upright cylinder: radius, height, optional z (bottom)
  Step,        ///< low step (box on the floor, typically 0.05-0.10 m high): size_x, size_y, height
  Desk,        ///< desk on four legs: size_x (width), size_y (depth), height (top surface)
  RoundTable,  ///< round table with one central foot: radius (top), height (top surface)
  RoundChair,  ///< round chair (stool): radius (seat), height (seat surface), central foot
  Shelf,       ///< overhang: a slab (size_x by size_y, top at height) on a thin back panel
};

/// Name used in YAML ("box", "cylinder", "step", "desk", "round_table", "round_chair",
/// "shelf").
const char* toString(ObstacleType type);

/// Optional motion of an obstacle: its centre follows the closed polyline
/// center -> waypoints[0] -> ... -> waypoints[n-1] -> center at constant speed (one
/// waypoint gives a back-and-forth motion at constant speed).
struct MotionSpec {
  std::vector<std::array<double, 2>> waypoints;  ///< world x, y in metres
  double speed_mps = 0.0;
  bool active() const { return !waypoints.empty() && speed_mps > 0.0; }
};

/// One obstacle as written in YAML. Units: metres and degrees. Which fields a type reads is
/// listed with ObstacleType; unused fields are 0.
struct ObstacleSpec {
  ObstacleType type = ObstacleType::Box;
  double x_m = 0.0;       ///< footprint centre
  double y_m = 0.0;
  double yaw_deg = 0.0;   ///< rotation about z (box, step, desk, shelf)
  double size_x_m = 0.0;  ///< footprint extent along the obstacle's x (box, step, desk, shelf)
  double size_y_m = 0.0;  ///< footprint extent along the obstacle's y
  double radius_m = 0.0;  ///< cylinder, round_table, round_chair
  double height_m = 0.0;  ///< vertical extent (box, cylinder, step) or top surface height
  double z_m = 0.0;       ///< bottom elevation (box, cylinder): floating solids
  MotionSpec motion;

  bool is3d() const;  ///< true for kinds with overhangs (desk, round table/chair, shelf, floating box)
};

/// A walled rectangular arena centred at the origin; the walls stand outside the interior.
struct ArenaSpec {
  double size_x_m = 8.0;  ///< interior extent along x
  double size_y_m = 8.0;
  double wall_height_m = 1.0;
  double wall_thickness_m = 0.1;
};

/// A complete scenario. Angles in degrees (the YAML units), so that a file loads back to the
/// identical value.
struct Scenario {
  std::string name;             ///< free text
  std::string family = "custom";  ///< random, office, coffee or custom
  std::uint64_t seed = 0;       ///< generator seed (informative for custom scenarios)
  int level = 0;                ///< curriculum level (random family)
  ArenaSpec arena;
  double start_x_m = 0.0, start_y_m = 0.0, start_yaw_deg = 0.0;
  double goal_x_m = 0.0, goal_y_m = 0.0;
  std::vector<ObstacleSpec> obstacles;

  Pose2D startPose() const;
  double startGoalDistance() const;
};

/// The primitives an obstacle expands to (world frame, at its centre position; `index` is
/// written into Primitive::obstacle). Furniture proportions are fixed and documented in
/// docs/scenario-format.md.
std::vector<Primitive> primitivesOf(const ObstacleSpec& obstacle, int index);
/// The four arena walls.
std::vector<Primitive> wallsOf(const ArenaSpec& arena);

/// Checks the arena and obstacle values only (what World needs). Throws Error like validate().
void validateGeometry(const Scenario& scenario);
/// Checks every value (finite, positive sizes, heights, start/goal inside the arena and
/// collision-free for `body`). Throws Error naming the field (`obstacles[3].size`) and value.
void validate(const Scenario& scenario, const RobotBody& body = {});

/// Grid search for a collision-free path of the robot's width: 8-connected search on a grid
/// of `cell_m` over the arena, a cell being free when the robot centred there keeps at least
/// `margin_m` of clearance (in the ground plane, from every primitive overlapping the robot's
/// height). margin_m must be at least cell_m/sqrt(2) so that straight moves between free
/// cells are collision-free. The goal counts as reached from a free cell within
/// `goal_tolerance_m` - cell_m of it. Moving obstacles are ignored (taken at time 0).
bool isSolvable(const Scenario& scenario, const RobotBody& body = {}, double cell_m = 0.05,
                double margin_m = 0.05, double goal_tolerance_m = 0.3);

/// One curriculum level of the random family.
struct CurriculumLevel {
  int num_obstacles = 4;
  double min_goal_distance_m = 1.0;
  double max_goal_distance_m = 2.0;
  int num_between = 1;      ///< obstacles placed across the start-goal segment
  double share_3d = 0.5;    ///< expected fraction of 3D kinds (desk, tables, chairs, shelf)
  int num_moving = 0;       ///< obstacles given a back-and-forth motion
};

/// Configuration of the random family. Default levels (0 = easiest, last = evaluation):
/// 0: 2 obstacles, goal 0.5-1 m; 1: 4, 1-2 m; 2: 6, 1-3 m; 3: 8, 2-3 m;
/// 4: 12 obstacles (60% 3D, 3 across the path), goal 3-4.5 m.
struct RandomScenarioConfig {
  ArenaSpec arena;
  std::vector<CurriculumLevel> levels = defaultCurriculum();
  double start_clearance_m = 0.25;  ///< free space kept around start and goal beyond the radius
  double start_yaw_spread_deg = 60.0;  ///< start heading = bearing to goal +- this (uniform)
  int max_attempts = 200;           ///< resampling budget for a solvable layout

  static std::vector<CurriculumLevel> defaultCurriculum();
  int finalLevel() const { return static_cast<int>(levels.size()) - 1; }
  /// Reads arena {size, wall_height, wall_thickness}, levels [ {obstacles, goal_distance:
  /// [min, max], between, share_3d, moving} ], start_clearance, start_yaw_spread,
  /// max_attempts. Unknown keys
  /// throw Error naming them.
  static RandomScenarioConfig fromYaml(const YAML::Node& node);
};

/// The three scenario families.
enum class Family { Random, Office, Coffee };
/// Parses "random", "office" or "coffee"; throws Error otherwise.
Family parseFamily(const std::string& name);
const char* toString(Family family);

/// Random walled arena at a curriculum level (clamped to the configured levels): start and
/// goal at the level's distance, `num_between` obstacles across the segment between them,
/// the rest anywhere; resampled from the same seeded stream until solvable. Throws Error if
/// no solvable layout is found within max_attempts.
Scenario generateRandom(std::uint64_t seed, int level, const RandomScenarioConfig& config = {});
/// Office-like room: a row of desks from wall to wall with one narrow passage (0.70-0.85 m)
/// between two desks, start and goal on opposite sides (so every path goes through the
/// passage), more desks, shelves and chairs on both sides.
Scenario generateOffice(std::uint64_t seed);
/// Coffee-like room: round tables with one foot, each with round chairs around it, start and
/// goal 3 m or more apart on opposite sides.
Scenario generateCoffee(std::uint64_t seed);
/// Dispatches on the family (level is used by the random family only).
Scenario generate(Family family, std::uint64_t seed, int level = 0,
                  const RandomScenarioConfig& random_config = {});

/// Reads a scenario file. Throws Error "FILE:LINE: field 'F': reason (value V)" for unknown
/// keys or types, missing or negative values, a start or goal inside an obstacle, ...
Scenario loadScenario(const std::string& path);
/// Parses YAML text (`source_name` stands for the file name in error messages).
Scenario parseScenario(const std::string& yaml_text, const std::string& source_name = "<string>");
/// Emits the YAML text of a scenario; parseScenario(toYaml(s)) == s exactly.
std::string toYaml(const Scenario& scenario);
/// Writes toYaml(scenario) atomically (temporary file, then rename). Throws Error on failure.
void saveScenario(const std::string& path, const Scenario& scenario);

bool operator==(const MotionSpec& a, const MotionSpec& b);
bool operator==(const ObstacleSpec& a, const ObstacleSpec& b);
bool operator==(const ArenaSpec& a, const ArenaSpec& b);
bool operator==(const Scenario& a, const Scenario& b);

}  // namespace drqn::sim
