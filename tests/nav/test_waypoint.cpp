// WaypointPlanner against a brute-force shortest path (Bellman-Ford relaxation to a fixed
// point with the documented cost model), and WaypointPolicy's steering and episode map.
#include "drqn/nav/control/waypoint.hpp"

#include "drqn/nav/control/policy.hpp"

#include "drqn/costmap/costmap.hpp"
#include "drqn/costmap/types.hpp"
#include "drqn/sim/env.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace drqn::nav {
namespace {

constexpr int kN = 60;
constexpr double kRes = 0.1;

std::vector<std::uint8_t> grid(int n = kN, std::uint8_t fill = costmap::FREE) {
  return std::vector<std::uint8_t>(static_cast<std::size_t>(n) * n, fill);
}
// The cell holding robot-frame point (x, y) on an n-cell grid (DESIGN.md orientation).
int cell(double x, double y, int n = kN) {
  const double half = 0.5 * n * kRes;
  return static_cast<int>(std::floor((half - x) / kRes)) * n + static_cast<int>(std::floor((half - y) / kRes));
}

// The documented cost model, computed independently: extra cost per metre of each cell.
std::vector<double> extraCosts(const std::vector<std::uint8_t>& m, int n, const WaypointConfig& c) {
  std::vector<double> extra(m.size(), 0.0);
  for (int i = 0; i < n * n; ++i) {
    double worst = 0.0;
    for (int j = 0; j < n * n; ++j) {
      if (m[static_cast<std::size_t>(j)] != costmap::OBSTACLE) continue;
      const double d = kRes * std::hypot(i / n - j / n, i % n - j % n);
      if (d < c.inflation_m || i == j) worst = std::max(worst, c.blocked_cost);
      else if (d < c.inflation_m + c.clearance_m)
        worst = std::max(worst, c.clearance_cost * (1.0 - (d - c.inflation_m) / c.clearance_m));
    }
    extra[static_cast<std::size_t>(i)] = worst + (m[static_cast<std::size_t>(i)] == costmap::UNKNOWN ? c.unknown_cost : 0.0);
  }
  return extra;
}

// Bellman-Ford from the start cell's 3x3 block to every cell.
std::vector<double> bruteForce(const std::vector<std::uint8_t>& m, int n, const WaypointConfig& c, double sx,
                               double sy) {
  const auto extra = extraCosts(m, n, c);
  const double half = 0.5 * n * kRes;
  std::vector<double> dist(m.size(), std::numeric_limits<double>::infinity());
  const int s = cell(sx, sy, n), sr = s / n, sc = s % n;
  for (int r = sr - 1; r <= sr + 1; ++r)
    for (int q = sc - 1; q <= sc + 1; ++q)
      if (r >= 0 && q >= 0 && r < n && q < n)
        dist[static_cast<std::size_t>(r * n + q)] =
            std::hypot(half - kRes * (r + 0.5) - sx, half - kRes * (q + 0.5) - sy);
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n * n; ++i) {
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int r = i / n + dr, q = i % n + dc;
          if ((dr == 0 && dc == 0) || r < 0 || q < 0 || r >= n || q >= n) continue;
          const int j = r * n + q;
          const double step = kRes * std::hypot(dr, dc) *
                              (1.0 + 0.5 * (extra[static_cast<std::size_t>(i)] + extra[static_cast<std::size_t>(j)]));
          if (dist[static_cast<std::size_t>(i)] + step < dist[static_cast<std::size_t>(j)] - 1e-12) {
            dist[static_cast<std::size_t>(j)] = dist[static_cast<std::size_t>(i)] + step;
            changed = true;
          }
        }
      }
    }
  }
  return dist;
}

TEST(WaypointPlanner, AGoalInPlainSightIsTheWaypoint) {
  WaypointPlanner p(WaypointConfig{}, kN, kRes);
  auto m = grid();
  const WaypointPlan plan = p.plan(m.data(), 0.0, 0.0, 2.0, 0.3);
  EXPECT_TRUE(plan.goal_reached);
  EXPECT_DOUBLE_EQ(plan.x_m, 2.0);
  EXPECT_DOUBLE_EQ(plan.y_m, 0.3);
  // An obstacle 0.45 m beside the line is within its clearance band (0.2 + 0.3 m): the waypoint
  // then lies 1 m along the grid path, which keeps away from it.
  m[static_cast<std::size_t>(cell(1.05, -0.25))] = costmap::OBSTACLE;
  const WaypointPlan side = p.plan(m.data(), 0.0, 0.0, 2.0, 0.3);
  EXPECT_FALSE(side.goal_reached);
  EXPECT_NEAR(std::hypot(side.x_m, side.y_m), 1.0, 0.1);
  EXPECT_GT(side.y_m, 0.0);
  EXPECT_NEAR(side.path_length_m, std::hypot(2.0, 0.3), 0.2);
  // Unknown cells do not hide a goal in sight.
  const auto unknown = grid(kN, costmap::UNKNOWN);
  EXPECT_TRUE(p.plan(unknown.data(), 0.0, 0.0, 2.0, 0.3).goal_reached);
}

TEST(WaypointPlanner, CostEqualsBruteForceAroundAWallWithAGap) {
  const int n = 24;  // 2.4 m: small enough for the brute force
  WaypointConfig c;
  c.unknown_cost = 0.5;
  WaypointPlanner p(c, n, kRes);
  auto m = grid(n);
  // A wall across the way 0.6 m ahead (row 5), a gap at columns 3-9 (y 0.25 to 0.85 m left).
  for (int q = 0; q < n; ++q)
    if (q < 3 || q > 9) m[static_cast<std::size_t>(5 * n + q)] = costmap::OBSTACLE;
  for (int r = 14; r < 20; ++r) m[static_cast<std::size_t>(r * n + 20)] = costmap::UNKNOWN;
  const double gx = 1.0, gy = 0.0;  // beyond the wall
  const WaypointPlan plan = p.plan(m.data(), -0.5, 0.0, gx, gy);
  const auto dist = bruteForce(m, n, c, -0.5, 0.0);
  EXPECT_NEAR(plan.cost, dist[static_cast<std::size_t>(cell(gx, gy, n))], 1e-6);  // float cell costs
  // The path crosses row 5 inside the gap.
  bool crossed = false;
  for (const auto& q : plan.path) {
    if (cell(q[0], q[1], n) / n != 5) continue;
    crossed = true;
    EXPECT_GT(q[1], 0.2) << "crossed the wall at y = " << q[1];
    EXPECT_LT(q[1], 0.9);
  }
  EXPECT_TRUE(crossed);
  // The waypoint lies on the gap's side (left), not straight at the goal.
  EXPECT_GT(std::atan2(plan.y_m + 0.0, plan.x_m + 0.5), 0.1);
}

TEST(WaypointPlanner, GoalOutsideTheGridIsReachedThroughTheBorder) {
  WaypointConfig c;
  WaypointPlanner p(c, kN, kRes);
  auto m = grid();
  // A long wall 1 m ahead from y = -3 to y = 2 (columns 10..59): the way round is on the left.
  for (int q = 10; q < kN; ++q) m[static_cast<std::size_t>(20 * kN + q)] = costmap::OBSTACLE;
  const WaypointPlan plan = p.plan(m.data(), 0.0, 0.0, 10.0, 0.0);
  const auto dist = bruteForce(m, kN, c, 0.0, 0.0);
  double best = std::numeric_limits<double>::infinity();
  const double half = 0.5 * kN * kRes;
  for (int i = 0; i < kN * kN; ++i) {
    const int r = i / kN, q = i % kN;
    if (r != 0 && q != 0 && r != kN - 1 && q != kN - 1) continue;
    best = std::min(best, dist[static_cast<std::size_t>(i)] +
                              std::hypot(half - kRes * (r + 0.5) - 10.0, half - kRes * (q + 0.5)));
  }
  EXPECT_NEAR(plan.cost, best, 1e-6);
  EXPECT_GT(plan.y_m, 0.3);  // heads left, round the wall's open end
  const auto& last = plan.path.back();
  EXPECT_TRUE(std::abs(last[0]) > 2.9 || std::abs(last[1]) > 2.9) << "ends on the border";
}

TEST(WaypointConfig, BadValuesNameTheField) {
  WaypointConfig c;
  c.lookahead_m = 0.0;
  try {
    c.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lookahead"), std::string::npos) << e.what();
  }
  c = {};
  c.inflation_m = -0.1;
  EXPECT_THROW(WaypointPlanner(c, kN, kRes), Error);
  EXPECT_THROW(WaypointPlanner(WaypointConfig{}, 1, kRes), Error);
}

TEST(WaypointConfig, YamlKeysAndModelMetadataRoundTrip) {
  const WaypointConfig c = WaypointConfig::fromYaml(YAML::Load(
      "{enabled: true, memory: false, inflation: 0.25, clearance: 0.4, clearance_cost: 3, unknown_cost: 0.5, "
      "blocked_cost: 20, lookahead: 1.5, world_size: 30}"));
  const ModelInfo info = modelInfoFromMetadata(waypointMetadata(c));
  const WaypointConfig& r = info.waypoints;
  EXPECT_TRUE(r.enabled);
  EXPECT_FALSE(r.memory);
  EXPECT_DOUBLE_EQ(r.inflation_m, 0.25);
  EXPECT_DOUBLE_EQ(r.clearance_m, 0.4);
  EXPECT_DOUBLE_EQ(r.clearance_cost, 3.0);
  EXPECT_DOUBLE_EQ(r.unknown_cost, 0.5);
  EXPECT_DOUBLE_EQ(r.blocked_cost, 20.0);
  EXPECT_DOUBLE_EQ(r.lookahead_m, 1.5);
  EXPECT_DOUBLE_EQ(r.world_size_m, 30.0);
  EXPECT_EQ(waypointMetadata(WaypointConfig{}), "");  // off: no keys
  EXPECT_FALSE(modelInfoFromMetadata("agent=dqn\n").waypoints.enabled);
  auto message = [](const std::string& yaml) {
    try {
      WaypointConfig::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{lookahed: 1}").find("lookahed"), std::string::npos);
  EXPECT_NE(message("{lookahead: far}").find("waypoints.lookahead"), std::string::npos);
  EXPECT_NE(message("{inflation: -1}").find("inflation"), std::string::npos);
  EXPECT_NE(message("[1, 2]").find("expected a map"), std::string::npos);
}

// Records the observations it is given; always drives straight on at 0.6 m/s.
class Recorder : public Policy {
 public:
  explicit Recorder(std::vector<sim::Observation>* seen) : seen_(seen) {}
  void reset() override {}
  int act(const sim::Observation& o) override {
    seen_->push_back(o);
    return 24;
  }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<Recorder>(*this); }
  std::string name() const override { return "recorder"; }

 private:
  std::vector<sim::Observation>* seen_;
};

sim::Observation observation(const std::vector<std::uint8_t>& map, float d, float b, float v, float w) {
  sim::Observation o;
  o.maps = map;
  o.state = {d, b, v, w};
  return o;
}

TEST(WaypointPolicy, SteersTheInnerPolicyAndKeepsTheRest) {
  std::vector<sim::Observation> seen;
  WaypointConfig c;
  c.memory = false;
  WaypointPolicy p(std::make_unique<Recorder>(&seen), c, costmap::CostmapConfig{});
  auto m = grid();
  for (int q = 0; q < 40; ++q) m[static_cast<std::size_t>(20 * kN + q)] = costmap::OBSTACLE;  // left part blocked
  EXPECT_EQ(p.act(observation(m, 2.0f, 0.0f, 0.2f, -0.3f)), 24);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_LT(seen[0].state[1], -0.1f);  // steered right, round the wall's end at y = -1 m
  EXPECT_FLOAT_EQ(seen[0].state[0], 2.0f);
  EXPECT_FLOAT_EQ(seen[0].state[2], 0.2f);
  EXPECT_FLOAT_EQ(seen[0].state[3], -0.3f);
  EXPECT_EQ(seen[0].maps, m);
  // Nothing in the way: the observation passes unchanged.
  p.act(observation(grid(), 2.0f, 0.4f, 0.0f, 0.0f));
  EXPECT_FLOAT_EQ(seen[1].state[1], 0.4f);
  EXPECT_EQ(p.name(), "recorder+waypoints");
  EXPECT_THROW(p.act(observation(std::vector<std::uint8_t>(100), 1.0f, 0.0f, 0.0f, 0.0f)), Error);
}

TEST(WaypointPolicy, EpisodeMapPlacesCellsByTheIntegratedHeadingAndTheGoal) {
  std::vector<sim::Observation> seen;
  WaypointConfig c;  // memory on, period 0.2 s
  WaypointPolicy p(std::make_unique<Recorder>(&seen), c, costmap::CostmapConfig{});
  p.reset();
  // Step 0: goal 4 m ahead; an obstacle cell 1 m ahead, 1 m left of the robot.
  auto m = grid(kN, costmap::UNKNOWN);
  m[static_cast<std::size_t>(cell(1.05, 1.05))] = costmap::OBSTACLE;
  p.act(observation(m, 4.0f, 0.0f, 0.0f, 0.0f));
  // World frame: the goal at the origin, x along the first heading; the robot at (-4, 0), so the
  // cell's centre is at (-2.95, 1.05).
  const int wn = 200;
  const auto& world = p.steering().episodeMap();
  ASSERT_EQ(world.size(), static_cast<std::size_t>(wn * wn));
  EXPECT_EQ(world[static_cast<std::size_t>(cell(-2.95, 1.05, wn))], costmap::OBSTACLE);
  // Step 1: the robot turned by ω·period = π/2 (left) in place; it now sees a free cell 1 m
  // ahead, i.e. world (-4, 1); the goal is now on its right.
  const float w = static_cast<float>(M_PI / 2 / 0.2);
  auto m1 = grid(kN, costmap::UNKNOWN);
  m1[static_cast<std::size_t>(cell(1.05, 0.05))] = costmap::FREE;
  p.act(observation(m1, 4.0f, static_cast<float>(-M_PI / 2), 0.0f, w));
  EXPECT_EQ(world[static_cast<std::size_t>(cell(-4.05, 1.05, wn))], costmap::FREE);
  EXPECT_EQ(world[static_cast<std::size_t>(cell(-2.95, 1.05, wn))], costmap::OBSTACLE) << "remembered";
  // reset() forgets the episode.
  p.reset();
  EXPECT_TRUE(p.steering().episodeMap().empty());
}

// fine: the episode map at the costmap memory's 0.05 m in the anchor's axes, origin at the memory
// cell corner at or below the goal; cells placed by world geometry computed here independently.
TEST(WaypointPolicy, FineEpisodeMapCopiesTheCostmapMemoryCellByCell) {
  std::vector<sim::Observation> seen;
  WaypointConfig c;
  c.fine = true;
  WaypointPolicy p(std::make_unique<Recorder>(&seen), c, costmap::CostmapConfig{});
  costmap::CostmapConfig mc;
  mc.raytrace_clearing = false;
  costmap::LocalCostmap map(mc);
  const pointcloud::DepthCamera camera;
  const double goal_x = 5.0, goal_y = 3.0;
  auto step = [&](const sim::Pose2D& pose, float x, float y, float z) {
    pointcloud::Cloud cloud;
    cloud.push_back(pointcloud::Point(x, y, z));
    map.update(cloud, costmap::Pose2D{pose.x_m, pose.y_m, pose.yaw_rad}, camera);
    sim::Observation o;
    o.maps.assign(std::size_t{3} * kN * kN, costmap::UNKNOWN);
    o.state = sim::observationState(pose, goal_x, goal_y, sim::Velocity{});
    p.sense(map);
    p.act(o);
  };
  // The cell of world point (wx, wy) in the episode map (anchor pose a, 400 cells of 0.05 m).
  const sim::Pose2D a{1.0, 2.0, 0.5};
  auto toAnchor = [&](double wx, double wy, double& x, double& y) {
    const double dx = wx - a.x_m, dy = wy - a.y_m;
    x = std::cos(a.yaw_rad) * dx + std::sin(a.yaw_rad) * dy;
    y = -std::sin(a.yaw_rad) * dx + std::cos(a.yaw_rad) * dy;
  };
  double gax, gay;
  toAnchor(goal_x, goal_y, gax, gay);
  const double ox = std::floor(gax / 0.05) * 0.05, oy = std::floor(gay / 0.05) * 0.05;
  auto episodeCell = [&](double wx, double wy) {
    double x, y;
    toAnchor(wx, wy, x, y);
    return static_cast<std::size_t>(std::floor((10.0 - (x - ox)) / 0.05) * 400 + std::floor((10.0 - (y - oy)) / 0.05));
  };
  auto world = [](const sim::Pose2D& pose, double x, double y, double& wx, double& wy) {
    wx = pose.x_m + std::cos(pose.yaw_rad) * x - std::sin(pose.yaw_rad) * y;
    wy = pose.y_m + std::sin(pose.yaw_rad) * x + std::cos(pose.yaw_rad) * y;
  };
  EXPECT_THROW(p.act(observation(grid(kN, costmap::UNKNOWN), 4.0f, 0.0f, 0.0f, 0.0f)), Error) << "no costmap sensed";
  p.reset();
  step(a, 1.52f, 0.33f, 0.3f);
  const auto& m = p.steering().episodeMap();
  ASSERT_EQ(m.size(), 400u * 400u);
  double wx, wy;
  world(a, 1.52, 0.33, wx, wy);
  EXPECT_EQ(m[episodeCell(wx, wy)], costmap::OBSTACLE);
  EXPECT_EQ(std::count(m.begin(), m.end(), costmap::OBSTACLE), 1);
  // The robot drove and turned: the first mark stays where it was, the second lands at its cell.
  const sim::Pose2D b{1.4, 2.3, 1.1};
  step(b, 2.01f, -0.77f, 0.6f);
  EXPECT_EQ(m[episodeCell(wx, wy)], costmap::OBSTACLE) << "remembered";
  double wx2, wy2;
  world(b, 2.01, -0.77, wx2, wy2);
  EXPECT_EQ(m[episodeCell(wx2, wy2)], costmap::OBSTACLE);
  EXPECT_EQ(std::count(m.begin(), m.end(), costmap::OBSTACLE), 2);
  // The plan starts at the robot's cell and ends at the goal's.
  const auto& plan = p.steering().lastPlan();
  ASSERT_FALSE(plan.path.empty());
  double rx, ry;
  toAnchor(b.x_m, b.y_m, rx, ry);
  EXPECT_LT(std::hypot(plan.path.front()[0] - (rx - ox), plan.path.front()[1] - (ry - oy)), 0.11);  // a 3x3 start
  EXPECT_LT(std::hypot(plan.path.back()[0] - (gax - ox), plan.path.back()[1] - (gay - oy)), 0.04);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_NEAR(seen[1].state[1], sim::observationState(b, goal_x, goal_y, sim::Velocity{})[1], 1e-5)
      << "nothing in the way: the goal's own bearing";
  // A new anchor (the costmap was reset) starts a new episode map.
  map.reset();
  step(b, 1.52f, 0.33f, 0.3f);
  EXPECT_EQ(std::count(m.begin(), m.end(), costmap::OBSTACLE), 1);
  // fine needs memory; the YAML key.
  WaypointConfig bad;
  bad.fine = true;
  bad.memory = false;
  EXPECT_THROW(bad.validate(), Error);
  EXPECT_TRUE(WaypointConfig::fromYaml(YAML::Load("{fine: true}")).fine);
}

// A recording policy steered on the fine episode map with the keys of `c`.
WaypointPolicy finePolicy(WaypointConfig c, std::vector<sim::Observation>* seen) {
  c.fine = true;
  return WaypointPolicy(std::make_unique<Recorder>(seen), c, costmap::CostmapConfig{});
}

// A costmap that only marks (no raytrace clearing): unseen cells stay UNKNOWN.
costmap::CostmapConfig markOnlyCostmap() {
  costmap::CostmapConfig mc;
  mc.raytrace_clearing = false;
  return mc;
}

// The start's shadow: floor seen 0.85-1.95 m away on every bearing but 60-120 degrees (rays
// stopped by something nearer than the camera's 0.8 m): there the unseen cells from 0.3 to
// 0.8 m are planned as obstacles, and the path to a goal on that side leaves round them.
TEST(WaypointPolicy, StartShadowPlansTheUnseenNearSideAsObstacles) {
  std::vector<sim::Observation> seen;
  WaypointConfig c;
  c.start_shadow_m = 0.8;
  WaypointPolicy p = finePolicy(c, &seen);
  costmap::LocalCostmap map(markOnlyCostmap());
  const double kDeg = 3.14159265358979323846 / 180.0;
  const sim::Pose2D start{0.0, 0.0, 0.0};
  const double goal_x = 0.12, goal_y = 4.07;  // off the cell corners: the origin is its cell's corner
  auto step = [&](const pointcloud::Cloud& cloud) {
    map.update(cloud, costmap::Pose2D{0.0, 0.0, 0.0}, pointcloud::DepthCamera{});
    sim::Observation o;
    o.maps.assign(std::size_t{3} * kN * kN, costmap::UNKNOWN);
    o.state = sim::observationState(start, goal_x, goal_y, sim::Velocity{});
    p.sense(map);
    p.act(o);
  };
  pointcloud::Cloud floor;
  for (int deg = 0; deg < 360; ++deg) {
    if (deg >= 60 && deg <= 120) continue;
    for (double r = 0.85; r < 2.0; r += 0.05)
      floor.push_back(pointcloud::Point(static_cast<float>(r * std::cos(deg * kDeg)),
                                        static_cast<float>(r * std::sin(deg * kDeg)), 0.0f));
  }
  step(floor);
  // Episode cells (anchor = the start, origin at the memory-cell corner below the goal).
  const double ox = std::floor(goal_x / 0.05) * 0.05, oy = std::floor(goal_y / 0.05) * 0.05;
  auto cell = [&](double bearing_deg, double r) {
    const double x = r * std::cos(bearing_deg * kDeg), y = r * std::sin(bearing_deg * kDeg);
    return static_cast<std::size_t>(std::floor((10.0 - (x - ox)) / 0.05) * 400 + std::floor((10.0 - (y - oy)) / 0.05));
  };
  const auto& world = p.steering().episodeMap();
  const auto& planned = p.steering().plannedMap();
  ASSERT_EQ(planned.size(), world.size());
  EXPECT_EQ(world[cell(90, 0.5)], costmap::UNKNOWN) << "the episode map itself is unchanged";
  EXPECT_EQ(planned[cell(90, 0.5)], costmap::OBSTACLE);
  EXPECT_EQ(planned[cell(70, 0.7)], costmap::OBSTACLE);
  EXPECT_EQ(planned[cell(90, 0.2)], costmap::UNKNOWN) << "inside the robot's radius + 0.05 m";
  EXPECT_EQ(planned[cell(90, 1.0)], costmap::UNKNOWN) << "beyond the blind radius";
  EXPECT_EQ(planned[cell(0, 0.5)], costmap::UNKNOWN) << "a seen bearing";
  EXPECT_EQ(planned[cell(180, 0.5)], costmap::UNKNOWN);
  // The path to the goal on the left leaves the start outside the shadow's bearings.
  const auto& plan = p.steering().lastPlan();
  ASSERT_FALSE(plan.path.empty());
  const double sx = -ox, sy = -oy;  // the start in the planner's frame
  bool checked = false;
  for (const auto& q : plan.path) {
    const double dx = q[0] - sx, dy = q[1] - sy, r = std::hypot(dx, dy);
    if (r < 0.6 || r > 0.8) continue;
    const double b = std::atan2(dy, dx) / kDeg;
    EXPECT_TRUE(b < 60 || b > 120) << "path point at bearing " << b << ", " << r << " m";
    checked = true;
  }
  EXPECT_TRUE(checked);
  // Floor seen later on 80-100 degrees lifts the shadow there, not on 60-75.
  pointcloud::Cloud more;
  for (int deg = 80; deg <= 100; ++deg)
    more.push_back(pointcloud::Point(static_cast<float>(1.2 * std::cos(deg * kDeg)),
                                     static_cast<float>(1.2 * std::sin(deg * kDeg)), 0.0f));
  step(more);
  EXPECT_EQ(planned[cell(90, 0.5)], costmap::UNKNOWN);
  EXPECT_EQ(planned[cell(70, 0.7)], costmap::OBSTACLE);
  // start_shadow needs fine; the YAML key.
  WaypointConfig bad;
  bad.start_shadow_m = 0.8;
  EXPECT_THROW(bad.validate(), Error);
  bad.fine = true;
  bad.start_shadow_m = -1;
  EXPECT_THROW(bad.validate(), Error);
  EXPECT_DOUBLE_EQ(WaypointConfig::fromYaml(YAML::Load("{fine: true, start_shadow: 0.8}")).start_shadow_m, 0.8);
}

TEST(WaypointPolicy, UnknownEdgePlansTheUnseenSideOfAnObstacleAsObstacle) {
  std::vector<sim::Observation> seen;
  WaypointConfig c;
  c.unknown_edge_m = 0.15;
  WaypointPolicy p = finePolicy(c, &seen);
  costmap::LocalCostmap map(markOnlyCostmap());
  const double goal_x = 0.12, goal_y = 4.07;
  // A box's face 2.0-2.1 m ahead, y in [-0.2, 0.2); the floor seen only in front of it.
  pointcloud::Cloud cloud;
  for (double x = 2.025; x < 2.1; x += 0.05)
    for (double y = -0.175; y < 0.2; y += 0.05) cloud.push_back(pointcloud::Point(float(x), float(y), 0.3f));
  for (double x = 1.025; x < 1.95; x += 0.05)
    for (double y = -0.475; y < 0.5; y += 0.05) cloud.push_back(pointcloud::Point(float(x), float(y), 0.0f));
  map.update(cloud, costmap::Pose2D{0.0, 0.0, 0.0}, pointcloud::DepthCamera{});
  sim::Observation o;
  o.maps.assign(std::size_t{3} * kN * kN, costmap::UNKNOWN);
  o.state = sim::observationState(sim::Pose2D{}, goal_x, goal_y, sim::Velocity{});
  p.sense(map);
  p.act(o);
  const double ox = std::floor(goal_x / 0.05) * 0.05, oy = std::floor(goal_y / 0.05) * 0.05;
  auto cell = [&](double x, double y) {
    return static_cast<std::size_t>(std::floor((10.0 - (x - ox)) / 0.05) * 400 + std::floor((10.0 - (y - oy)) / 0.05));
  };
  const auto& world = p.steering().episodeMap();
  const auto& planned = p.steering().plannedMap();
  ASSERT_EQ(planned.size(), world.size());
  EXPECT_EQ(world[cell(2.125, 0.025)], costmap::UNKNOWN) << "the episode map itself is unchanged";
  EXPECT_EQ(planned[cell(2.125, 0.025)], costmap::OBSTACLE) << "0.05 m behind the face";
  EXPECT_EQ(planned[cell(2.025, 0.225)], costmap::OBSTACLE) << "0.05 m beside it";
  EXPECT_EQ(planned[cell(2.175, 0.275)], costmap::OBSTACLE) << "0.14 m off its corner";
  EXPECT_EQ(planned[cell(2.325, 0.025)], costmap::UNKNOWN) << "0.25 m behind it";
  EXPECT_EQ(planned[cell(1.925, 0.025)], costmap::FREE) << "seen floor stays free";
  EXPECT_EQ(planned[cell(2.025, 0.025)], costmap::OBSTACLE);
  EXPECT_EQ(planned[cell(0.025, 0.025)], world[cell(0.025, 0.025)]) << "far from obstacles: unchanged";
  // The key, its range, and memory.
  EXPECT_DOUBLE_EQ(WaypointConfig::fromYaml(YAML::Load("{unknown_edge: 0.1}")).unknown_edge_m, 0.1);
  WaypointConfig bad;
  bad.unknown_edge_m = -0.1;
  EXPECT_THROW(bad.validate(), Error);
  bad.unknown_edge_m = 0.1;
  bad.memory = false;
  EXPECT_THROW(bad.validate(), Error);
}

// A policy with a fixed action that may claim its fallback drove (a RecoveryPolicy's stall).
class Fixed : public Policy {
 public:
  Fixed(int action, bool fallback) : action_(action), fallback_(fallback) {}
  void reset() override {}
  int act(const sim::Observation&) override { return action_; }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<Fixed>(*this); }
  std::string name() const override { return "fixed"; }
  Driver driver() const override { return fallback_ ? Driver::Fallback : Driver::Policy; }

 private:
  int action_;
  bool fallback_;
};

// A wall of OBSTACLE cells across the robot-frame line x = 1.05 m, open for |y - gap_y| < half_gap.
std::vector<std::uint8_t> wallWithGap(double gap_y, double half_gap) {
  auto m = grid();
  for (int q = 0; q < kN; ++q) {
    const double y = 0.5 * kN * kRes - kRes * (q + 0.5);
    if (std::fabs(y - gap_y) >= half_gap) m[static_cast<std::size_t>(cell(1.05, y))] = costmap::OBSTACLE;
  }
  return m;
}

WaypointPolicy trackedPolicy(std::unique_ptr<Policy> inner, const TrackerConfig& t = [] {
  TrackerConfig c;
  c.enabled = true;
  return c;
}()) {
  WaypointConfig c;
  c.memory = false;
  WaypointPolicy p(std::move(inner), c, costmap::CostmapConfig{});
  p.setTracker(t);
  return p;
}

TEST(PassageTracker, DrivesThroughAGapStraightAhead) {
  // Seven free cells (0.7 m) centred 0.05 m right of the robot (on its cell's centre), goal 2.5 m
  // ahead: the path runs through the gap, 0.40 m from the nearest obstacle centres (< 0.5 m).
  auto p = trackedPolicy(std::make_unique<Fixed>(3, false));
  const int a = p.act(observation(wallWithGap(-0.05, 0.39), 2.5f, 0.0f, 0.0f, 0.0f));
  EXPECT_TRUE(p.tracked());
  EXPECT_EQ(p.driver(), Driver::Tracker);
  EXPECT_EQ(a / 7, 3) << "forward at 0.6 m/s, action " << a;
  EXPECT_EQ(a, p.steering().trackerAction());
}

TEST(PassageTracker, TurnsInPlaceTowardAGapToTheSide) {
  // The gap 1.35 m to the left of the robot, the goal straight ahead behind the wall: the path
  // leads left, its point 0.3 m along lies more than 20 degrees off the heading.
  auto p = trackedPolicy(std::make_unique<Fixed>(24, false));
  EXPECT_EQ(p.act(observation(wallWithGap(1.35, 0.39), 2.5f, 0.0f, 0.0f, 0.0f)), 6);  // (0, +0.9)
  EXPECT_TRUE(p.tracked());
  // Mirrored: to the right.
  EXPECT_EQ(p.act(observation(wallWithGap(-1.45, 0.39), 2.5f, 0.0f, 0.0f, 0.0f)), 0);  // (0, -0.9)
}

TEST(PassageTracker, LeavesOpenSpaceAndStallsToTheInnerPolicy) {
  // Nothing within 0.5 m of the path: the inner policy drives.
  auto open = trackedPolicy(std::make_unique<Fixed>(17, false));
  EXPECT_EQ(open.act(observation(grid(), 2.5f, 0.3f, 0.0f, 0.0f)), 17);
  EXPECT_FALSE(open.tracked());
  EXPECT_EQ(open.driver(), Driver::Policy);
  EXPECT_EQ(open.steering().trackerAction(), -1);
  // A gap, but the inner policy's recovery fallback is driving: the fallback comes first.
  auto stalled = trackedPolicy(std::make_unique<Fixed>(17, true));
  EXPECT_EQ(stalled.act(observation(wallWithGap(-0.05, 0.39), 2.5f, 0.0f, 0.0f, 0.0f)), 17);
  EXPECT_FALSE(stalled.tracked());
  EXPECT_EQ(stalled.driver(), Driver::Fallback);
  // A one-cell gap (obstacle centres 0.1 m from its middle, within the 0.2 m inflation): the map
  // shows no room for the tracker; the inner policy drives.
  auto tight = trackedPolicy(std::make_unique<Fixed>(17, false));
  EXPECT_EQ(tight.act(observation(wallWithGap(-0.05, 0.06), 2.5f, 0.0f, 0.0f, 0.0f)), 17);
  EXPECT_FALSE(tight.tracked());
  // The tracker off (the default): the inner policy drives through the same gap.
  WaypointConfig c;
  c.memory = false;
  WaypointPolicy off(std::make_unique<Fixed>(17, false), c, costmap::CostmapConfig{});
  EXPECT_EQ(off.act(observation(wallWithGap(-0.05, 0.39), 2.5f, 0.0f, 0.0f, 0.0f)), 17);
  EXPECT_FALSE(off.tracked());
  // A clone keeps the tracker.
  auto clone = trackedPolicy(std::make_unique<Fixed>(3, false)).clone();
  EXPECT_EQ(clone->act(observation(wallWithGap(1.35, 0.39), 2.5f, 0.0f, 0.0f, 0.0f)), 6);
}

TEST(TrackerConfig, BadValuesAndKeysNameTheField) {
  auto message = [](const TrackerConfig& c) {
    try {
      c.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TrackerConfig c;
  c.speed_mps = 0.3;
  EXPECT_NE(message(c).find("speed = 0.3"), std::string::npos) << message(c);
  c = {};
  c.lookahead_m = 0.0;
  EXPECT_NE(message(c).find("lookahead"), std::string::npos) << message(c);
  c = {};
  c.clearance_m = -1.0;
  EXPECT_NE(message(c).find("clearance"), std::string::npos) << message(c);
  EXPECT_THROW(TrackerConfig::fromYaml(YAML::Load("{enabled: true, width: 2}")), Error);
  try {
    TrackerConfig::fromYaml(YAML::Load("{horizon: far}"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.horizon"), std::string::npos) << e.what();
  }
  const TrackerConfig y =
      TrackerConfig::fromYaml(YAML::Load("{enabled: true, clearance: 0.4, horizon: 1.5, lookahead: 0.25, turn: 30, speed: 0.4}"));
  EXPECT_TRUE(y.enabled);
  EXPECT_DOUBLE_EQ(y.clearance_m, 0.4);
  EXPECT_DOUBLE_EQ(y.horizon_m, 1.5);
  EXPECT_DOUBLE_EQ(y.lookahead_m, 0.25);
  EXPECT_DOUBLE_EQ(y.turn_deg, 30.0);
  EXPECT_DOUBLE_EQ(y.speed_mps, 0.4);
  EXPECT_FALSE(TrackerConfig::fromYaml(YAML::Node()).enabled);
  WaypointConfig w;
  WaypointSteering steering(w, costmap::CostmapConfig{});
  TrackerConfig bad;
  bad.turn_deg = 200.0;
  EXPECT_THROW(steering.setTracker(bad), Error);
}

}  // namespace
}  // namespace drqn::nav
