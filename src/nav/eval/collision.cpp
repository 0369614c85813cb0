#include "drqn/nav/eval/collision.hpp"

#include "drqn/costmap/types.hpp"
#include "drqn/nav/control/policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace drqn::nav {

const char* toString(CollisionCause::Map map) {
  switch (map) {
    case CollisionCause::Map::Obstacle: return "obstacle";
    case CollisionCause::Map::Unknown: return "unknown";
    case CollisionCause::Map::Free: return "free";
  }
  return "?";
}

CollisionCause diagnoseCollision(const sim::Scenario& scenario,
                                 const std::vector<sim::Primitive>& primitives,
                                 const sim::RobotBody& body, const sim::Pose2D& hit,
                                 const std::uint8_t* image, int rows, int cols,
                                 double resolution_m, const sim::Pose2D& sensed) {
  // The deepest overlap in the ground plane among the primitives within the body's height.
  const sim::Primitive* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& p : primitives) {
    if (p.z_min_m >= body.height_m || p.z_max_m <= 0.0) continue;
    const double d = p.footprintDistance(hit.x_m, hit.y_m);
    if (d < body.radius_m && d < best_d) {
      best = &p;
      best_d = d;
    }
  }
  if (!best) throw Error("collision diagnosis: no obstacle overlaps the robot at (" +
                         std::to_string(hit.x_m) + ", " + std::to_string(hit.y_m) + ")");
  CollisionCause cause;
  cause.obstacle = best->obstacle;
  if (best->obstacle >= 0) {
    if (best->obstacle >= static_cast<int>(scenario.obstacles.size()))
      throw Error("collision diagnosis: primitive of obstacle " + std::to_string(best->obstacle) +
                  " but the scenario has " + std::to_string(scenario.obstacles.size()));
    cause.type = sim::toString(scenario.obstacles[static_cast<std::size_t>(best->obstacle)].type);
  }
  // A part above the costmap's floor band does not reach the floor.
  cause.elevated = best->z_min_m > costmap::CostmapConfig{}.floor_height_m;

  // Cells touching both the disk and the footprint: centres within half a diagonal of each.
  const double touch = 0.5 * std::sqrt(2.0) * resolution_m;
  const double half_x = 0.5 * rows * resolution_m, half_y = 0.5 * cols * resolution_m;
  const double c = std::cos(sensed.yaw_rad), s = std::sin(sensed.yaw_rad);
  bool any_obstacle = false, any_unknown = false;
  for (int r = 0; r < rows; ++r) {
    const double xr = half_x - (r + 0.5) * resolution_m;
    for (int k = 0; k < cols; ++k) {
      const double yr = half_y - (k + 0.5) * resolution_m;
      const double wx = sensed.x_m + c * xr - s * yr, wy = sensed.y_m + s * xr + c * yr;
      if (std::hypot(wx - hit.x_m, wy - hit.y_m) > body.radius_m + touch) continue;
      if (best->footprintDistance(wx, wy) > touch) continue;
      const std::uint8_t v = image[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + k];
      any_obstacle |= v == costmap::OBSTACLE;
      any_unknown |= v == costmap::UNKNOWN;
    }
  }
  cause.map = any_obstacle  ? CollisionCause::Map::Obstacle
              : any_unknown ? CollisionCause::Map::Unknown
                            : CollisionCause::Map::Free;
  return cause;
}

CollisionSummary summarizeCollisions(const std::vector<CollisionCause>& causes) {
  CollisionSummary s;
  for (const auto& c : causes) {
    ++s.collisions;
    s.in_costmap += c.map == CollisionCause::Map::Obstacle;
    s.unknown += c.map == CollisionCause::Map::Unknown;
    s.free += c.map == CollisionCause::Map::Free;
    s.elevated += c.elevated;
    ++s.by_type[c.type];
  }
  return s;
}

std::string collisionLine(const CollisionSummary& s) {
  std::ostringstream os;
  os << s.collisions << " collisions: the costmap showed the obstacle in " << s.in_costmap
     << ", unknown cells in " << s.unknown << ", free cells in " << s.free << "; " << s.elevated
     << " on parts above the floor";
  if (!s.by_type.empty()) {
    // Most frequent first, then by name.
    std::vector<std::pair<std::string, int>> types(s.by_type.begin(), s.by_type.end());
    std::stable_sort(types.begin(), types.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    os << "; by type:";
    for (std::size_t i = 0; i < types.size(); ++i)
      os << (i ? ", " : " ") << types[i].first << " " << types[i].second;
  }
  return os.str();
}

}  // namespace drqn::nav
