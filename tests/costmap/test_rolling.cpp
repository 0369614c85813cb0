// Rolling the window with the robot: whole and fractional cells, 90 and 7 degree turns, and a
// 360 degree loop that must bring a static obstacle back to where it was.
#include "costmap_test_util.hpp"

#include <algorithm>
#include <cstring>
#include <random>
#include <set>
#include <utility>

namespace drqn::costmap::test {
namespace {

const pointcloud::DepthCamera kCamera;
constexpr double kPi = 3.14159265358979323846;

// A fixed random pattern of obstacle and floor points in the robot frame (seed 7).
std::vector<P> pattern() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-2.95f, 2.95f);
  std::vector<P> pts;
  for (int k = 0; k < 60; ++k) pts.push_back({pos(rng), pos(rng), 0.3f});
  for (int k = 0; k < 120; ++k) pts.push_back({pos(rng), pos(rng), 0.0f});
  return pts;
}

bool isFootprint(const LocalCostmap& map, int r, int c) { return map.at(r, c) == FOOTPRINT; }

// new(r, c) == old(r - dr, c - dc), UNKNOWN where that falls outside; footprint cells (of
// either image) are skipped since they hide what is under them.
void expectShifted(const LocalCostmap& before, const LocalCostmap& after, int dr, int dc) {
  int compared = 0, known = 0;
  for (int r = 0; r < 60; ++r) {
    for (int c = 0; c < 60; ++c) {
      if (isFootprint(after, r, c)) continue;
      const int sr = r - dr, sc = c - dc;
      if (sr < 0 || sr >= 60 || sc < 0 || sc >= 60) {
        EXPECT_EQ(after.at(r, c), UNKNOWN) << "entering cell (" << r << ", " << c << ")";
        continue;
      }
      if (isFootprint(before, sr, sc)) continue;
      EXPECT_EQ(after.at(r, c), before.at(sr, sc)) << "cell (" << r << ", " << c << ")";
      ++compared;
      known += before.at(sr, sc) != UNKNOWN;
    }
  }
  EXPECT_GT(known, 50);  // the pattern was really there
  EXPECT_GT(compared, 2000);
}

// Every obstacle point's true cell at `pose` has an OBSTACLE within one cell, and every
// OBSTACLE cell is within one cell of some true cell.
void expectNear(const LocalCostmap& map, const Pose2D& pose,
                const std::vector<std::pair<double, double>>& world_obstacles,
                const std::string& what, double lost_within_m = 1e9) {
  std::set<std::pair<int, int>> truth, must_see;
  for (const auto& w : world_obstacles) {
    double x, y;
    worldToRobot(pose, w.first, w.second, x, y);
    int r, c;
    if (!map.cellOf(x, y, r, c)) continue;
    truth.insert({r, c});
    if (std::hypot(x, y) <= lost_within_m) must_see.insert({r, c});
  }
  auto near = [](int r0, int c0, int r1, int c1) {
    return std::abs(r0 - r1) <= 1 && std::abs(c0 - c1) <= 1;
  };
  for (const auto& t : must_see) {
    if (t.first < 1 || t.first > 58 || t.second < 1 || t.second > 58) continue;  // edge
    bool found = false;
    for (int dr = -1; dr <= 1 && !found; ++dr)
      for (int dc = -1; dc <= 1 && !found; ++dc)
        found = map.at(t.first + dr, t.second + dc) == OBSTACLE;
    EXPECT_TRUE(found) << what << ": obstacle at cell (" << t.first << ", " << t.second
                       << ") lost";
  }
  for (int r = 0; r < 60; ++r) {
    for (int c = 0; c < 60; ++c) {
      if (map.at(r, c) != OBSTACLE) continue;
      bool ok = false;
      for (const auto& t : truth) ok = ok || near(r, c, t.first, t.second);
      EXPECT_TRUE(ok) << what << ": OBSTACLE at (" << r << ", " << c << ") has drifted";
    }
  }
}

// Number of 8-connected pieces of OBSTACLE cells.
int components(const LocalCostmap& map) {
  std::vector<int> seen(3600, 0);
  int pieces = 0;
  for (int k = 0; k < 3600; ++k) {
    if (seen[k] || map.data()[k] != OBSTACLE) continue;
    ++pieces;
    std::vector<int> todo{k};
    seen[k] = 1;
    while (!todo.empty()) {
      const int q = todo.back();
      todo.pop_back();
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int r = q / 60 + dr, c = q % 60 + dc;
          if (r < 0 || r >= 60 || c < 0 || c >= 60) continue;
          const int n = r * 60 + c;
          if (!seen[n] && map.data()[n] == OBSTACLE) {
            seen[n] = 1;
            todo.push_back(n);
          }
        }
      }
    }
  }
  return pieces;
}

LocalCostmap patterned(const Pose2D& pose) {
  LocalCostmap map(markOnly());
  map.update(cloudOf(pattern()), pose, kCamera);
  return map;
}

Pose2D along(const Pose2D& p, double forward, double left, double turn = 0) {
  double wx, wy;
  robotToWorld(p, forward, left, wx, wy);
  return {wx, wy, p.yaw_rad + turn};
}

TEST(CostmapRolling, WholeCellsForward) {
  const LocalCostmap before = patterned({});
  LocalCostmap after = before;
  after.update({}, {0.3, 0.0, 0.0}, kCamera);
  expectShifted(before, after, 3, 0);
  for (int c = 0; c < 60; ++c) EXPECT_EQ(after.at(0, c), UNKNOWN);
}

TEST(CostmapRolling, WholeCellsSidewaysAndBackwards) {
  const LocalCostmap before = patterned({});
  LocalCostmap right = before;
  right.update({}, {0.0, -0.2, 0.0}, kCamera);
  expectShifted(before, right, 0, -2);
  LocalCostmap back_left = before;
  back_left.update({}, {-0.4, 0.1, 0.0}, kCamera);
  expectShifted(before, back_left, -4, 1);
}

TEST(CostmapRolling, WholeCellsFromAnArbitraryFirstPose) {
  const Pose2D start{5.0, -3.0, 1.0};
  const LocalCostmap before = patterned(start);
  LocalCostmap after = before;
  after.update({}, along(start, 0.3, -0.2), kCamera);
  expectShifted(before, after, 3, -2);
}

TEST(CostmapRolling, FractionalCells) {
  LocalCostmap map(markOnly());
  map.update(cloudOf({{2.03f, 0.03f, 0.3f}, {2.07f, 0.53f, 0.3f}, {-1.02f, -0.53f, 0.3f}}), {},
             kCamera);
  ASSERT_EQ(map.at(9, 29), OBSTACLE);
  ASSERT_EQ(map.at(9, 24), OBSTACLE);
  ASSERT_EQ(map.at(40, 35), OBSTACLE);
  // Half a cell forward and half a cell left: marks move with the 0.05 m memory grid.
  map.update({}, {0.05, 0.05, 0.0}, kCamera);
  EXPECT_EQ(map.at(10, 30), OBSTACLE);  // (1.98, -0.02)
  EXPECT_EQ(map.at(9, 25), OBSTACLE);   // (2.02, 0.48)
  EXPECT_EQ(map.at(40, 35), OBSTACLE);  // (-1.07, -0.58)
  EXPECT_EQ(countOf(map, OBSTACLE), 3);
  // An arbitrary fraction: every mark within one cell of the truth.
  const std::vector<std::pair<double, double>> world = {{2.03, 0.03}, {2.07, 0.53}, {-1.02, -0.53}};
  for (const Pose2D p : {Pose2D{0.037, -0.061, 0.0}, Pose2D{0.51, 0.33, 0.0}}) {
    map.update({}, p, kCamera);
    expectNear(map, p, world, "translation");
    EXPECT_EQ(countOf(map, OBSTACLE), 3);
  }
}

TEST(CostmapRolling, QuarterTurnsAreExact) {
  const LocalCostmap before = patterned({});
  for (const double turn : {kPi / 2, -kPi / 2}) {
    LocalCostmap after = before;
    after.update({}, {0.0, 0.0, turn}, kCamera);
    int known = 0;
    for (int r = 0; r < 60; ++r) {
      for (int c = 0; c < 60; ++c) {
        // Left turn: (r, c) -> (c, 59 - r); right turn: (r, c) -> (59 - c, r).
        const int nr = turn > 0 ? c : 59 - c;
        const int nc = turn > 0 ? 59 - r : r;
        if (isFootprint(before, r, c) || isFootprint(after, nr, nc)) continue;
        EXPECT_EQ(after.at(nr, nc), before.at(r, c)) << "cell (" << r << ", " << c << ")";
        known += before.at(r, c) != UNKNOWN;
      }
    }
    EXPECT_GT(known, 50);
  }
}

TEST(CostmapRolling, SevenDegreesKeepsAWallThinAndWhole) {
  LocalCostmap map(markOnly());
  std::vector<std::pair<double, double>> world;
  std::vector<P> pts;
  for (int k = 0; k < 40; ++k) {
    const double y = -0.975 + 0.05 * k;
    world.push_back({2.025, y});
    pts.push_back({2.025f, static_cast<float>(y), 0.4f});
  }
  map.update(cloudOf(pts), {}, kCamera);
  ASSERT_EQ(countOf(map, OBSTACLE), 20);
  const double turn = 7.0 * kPi / 180.0;
  for (const Pose2D p : {Pose2D{0, 0, turn}, Pose2D{0, 0, -turn}, Pose2D{0.3, 0.1, 2 * turn}}) {
    map.update({}, p, kCamera);
    expectNear(map, p, world, "7 degree turn");
    // No smear: about one cell per 0.1 m of wall, and no gap (one 8-connected piece).
    const int n = countOf(map, OBSTACLE);
    EXPECT_GE(n, 20);
    EXPECT_LE(n, 26);
    EXPECT_EQ(components(map), 1);
  }
  // Back to the start: identical to the first image.
  LocalCostmap fresh(markOnly());
  fresh.update(cloudOf(pts), {}, kCamera);
  map.update({}, {}, kCamera);
  EXPECT_EQ(0, std::memcmp(map.data(), fresh.data(), 3600));
}

// The robot drives a circle of radius 0.8 m back to its start, 72 steps of 5 degrees, and
// spins in place in 7 degree steps; the obstacles seen once at the start never drift by more
// than a cell, and the image at the start pose is the same as at the beginning.
TEST(CostmapRolling, FullLoopKeepsStaticObstacles) {
  const Pose2D start{1.0, 2.0, 0.4};
  std::vector<P> pts;
  std::vector<std::pair<double, double>> world;
  for (const auto& q : std::vector<std::pair<double, double>>{
           {1.525, 0.525}, {1.575, 0.525}, {1.525, 0.575}, {1.575, 0.575},  // a small box
           {-0.85, 1.15}, {0.45, -1.15}, {1.65, -0.45}}) {
    pts.push_back({static_cast<float>(q.first), static_cast<float>(q.second), 0.3f});
    double wx, wy;
    robotToWorld(start, q.first, q.second, wx, wy);
    world.push_back({wx, wy});
  }
  // Every point stays within 3 m of the robot on this loop, so none leaves the window.
  LocalCostmap map(markOnly());
  map.update(cloudOf(pts), start, kCamera);
  const std::vector<std::uint8_t> first(map.data(), map.data() + 3600);
  const double radius = 0.8;
  for (int k = 1; k <= 72; ++k) {
    const double th = 2 * kPi * k / 72;
    // Centre of the circle 0.8 m to the robot's left at the start.
    const Pose2D p = along(start, radius * std::sin(th), radius * (1 - std::cos(th)), th);
    map.update({}, p, kCamera, 0.2 * k);
    expectNear(map, p, world, "loop step " + std::to_string(k));
  }
  EXPECT_EQ(0, std::memcmp(map.data(), first.data(), 3600)) << "after the loop";
  for (int k = 1; k <= 52; ++k) {  // 364 degrees in place, then back by 4
    const Pose2D p{start.x_m, start.y_m, start.yaw_rad + 7.0 * kPi / 180.0 * k};
    map.update({}, p, kCamera, 20.0 + 0.2 * k);
    expectNear(map, p, world, "spin step " + std::to_string(k));
  }
  map.update({}, {start.x_m, start.y_m, start.yaw_rad + 2 * kPi}, kCamera, 40.0);
  EXPECT_EQ(0, std::memcmp(map.data(), first.data(), 3600)) << "after the spin";
}

TEST(CostmapRolling, CellsThatLeaveTheWindowAreForgotten) {
  LocalCostmap map(markOnly());
  map.update(cloudOf({{2.55f, 0.05f, 0.3f}}), {}, kCamera);
  ASSERT_EQ(map.at(4, 29), OBSTACLE);
  map.update({}, {-0.5, 0.0, 0.0}, kCamera);  // back 0.5 m: the mark is 3.05 m ahead
  EXPECT_EQ(countOf(map, OBSTACLE), 0);
  map.update({}, {0.0, 0.0, 0.0}, kCamera);  // return: the cell comes back UNKNOWN
  EXPECT_EQ(map.at(4, 29), UNKNOWN);
  // A 45 degree turn moves the corners out of the window and back in.
  LocalCostmap corner(markOnly());
  corner.update(cloudOf({{2.85f, 2.85f, 0.3f}}), {}, kCamera);
  ASSERT_EQ(corner.at(1, 1), OBSTACLE);
  corner.update({}, {0, 0, kPi / 4}, kCamera);
  EXPECT_EQ(countOf(corner, OBSTACLE), 0);
  corner.update({}, {0, 0, 0}, kCamera);
  EXPECT_EQ(countOf(corner, OBSTACLE), 0);
}

TEST(CostmapRolling, LongDriveScrollsTheMemory) {
  LocalCostmap map(markOnly());
  Pose2D p{0, 0, 0.3};
  std::vector<std::pair<double, double>> world;
  for (int k = 0; k < 40; ++k) {
    // Mark a point 1.5 m ahead, then drive 0.15 m forward with a slight turn.
    double wx, wy;
    robotToWorld(p, 1.55, 0.05, wx, wy);
    world.push_back({wx, wy});
    map.update(cloudOf({{1.55f, 0.05f, 0.3f}}), p, kCamera);
    // Points now within 2.8 m were never farther (the robot drove towards them, then past),
    // so they never left the window and must still be there.
    expectNear(map, p, world, "drive step " + std::to_string(k), 2.8);
    p = along(p, 0.15, 0.0, 0.05);
  }
}

TEST(CostmapRolling, MemoryHoldsEachMarkInItsAnchorFrameCell) {
  LocalCostmap map(markOnly());
  const Pose2D start{1.0, -0.5, 0.3};
  Pose2D p = start;
  std::vector<std::pair<double, double>> world;
  for (int k = 0; k < 25; ++k) {
    double mx, my;
    robotToWorld(p, 1.53, 0.07, mx, my);  // off the cell edges (the cloud is float)
    world.push_back({mx, my});
    map.update(cloudOf({{1.53f, 0.07f, 0.3f}}), p, kCamera);
    const LocalCostmap::Memory mem = map.memory();
    ASSERT_EQ(mem.size, 194);  // 2 ceil((3 sqrt 2 + 0.5) / 0.05) + 4
    ASSERT_DOUBLE_EQ(mem.resolution_m, 0.05);
    ASSERT_EQ(mem.anchor.x_m, start.x_m);
    ASSERT_EQ(mem.anchor.yaw_rad, start.yaw_rad);
    // Anchor-frame memory index of a world point.
    auto index = [&](double wx, double wy) {
      double ax, ay;
      worldToRobot(mem.anchor, wx, wy, ax, ay);
      const long i = static_cast<long>(std::floor(ax / 0.05)) - mem.origin_i;
      const long j = static_cast<long>(std::floor(ay / 0.05)) - mem.origin_j;
      return (i < 0 || j < 0 || i >= mem.size || j >= mem.size) ? -1L : i * mem.size + j;
    };
    std::set<long> marked;
    for (const auto& w : world) {
      double x, y;
      worldToRobot(p, w.first, w.second, x, y);
      const long i = index(w.first, w.second);
      if (std::hypot(x, y) <= 2.8) {
        ASSERT_GE(i, 0);
        EXPECT_EQ(mem.cells[i], OBSTACLE) << "step " << k << ": mark at (" << w.first << ", " << w.second << ")";
      }
      if (i >= 0) marked.insert(i);
    }
    // Every OBSTACLE memory cell holds a mark, and its centre lies in an OBSTACLE image cell.
    int obstacles = 0;
    for (long i = 0; i < static_cast<long>(mem.size) * mem.size; ++i) {
      if (mem.cells[i] != OBSTACLE) continue;
      ++obstacles;
      EXPECT_TRUE(marked.count(i)) << "step " << k << ": memory cell " << i << " holds no mark";
      double wx, wy, x, y;
      robotToWorld(mem.anchor, (mem.origin_i + i / mem.size + 0.5) * 0.05, (mem.origin_j + i % mem.size + 0.5) * 0.05,
                   wx, wy);
      worldToRobot(p, wx, wy, x, y);
      int r, c;
      ASSERT_TRUE(map.cellOf(x, y, r, c));
      EXPECT_EQ(map.at(r, c), OBSTACLE);
    }
    EXPECT_GE(obstacles, 1);
    p = along(p, 0.15, 0.0, 0.05);
  }
  EXPECT_NE(map.memory().origin_i, -97);  // the grid scrolled on the way
}

}  // namespace
}  // namespace drqn::costmap::test
