// ActionShield: which of the 28 actions come nearer than robot radius + margin to an OBSTACLE
// cell of the robot-centred map within the horizon, checked against the unicycle arcs by hand.
#include "drqn/nav/control/shield.hpp"

#include "drqn/nav/control/policy.hpp"
#include "drqn/sim/robot.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <vector>

namespace drqn::nav {
namespace {

constexpr int kN = 60;

std::vector<std::uint8_t> map(std::uint8_t fill = costmap::FREE) {
  return std::vector<std::uint8_t>(kN * kN, fill);
}

ActionShield shield(double horizon = 0.4, double margin = 0.05) {
  ShieldConfig c;
  c.enabled = true;
  c.horizon_s = horizon;
  c.margin_m = margin;
  return ActionShield(c, costmap::CostmapConfig{}, 0.25);
}

// Bits of the actions with linear velocity index iv.
std::uint32_t speedBits(int iv) { return 0x7Fu << (7 * iv); }

TEST(Shield, NothingMarkedVetoesNothing) {
  const ActionShield s = shield();
  EXPECT_EQ(s.unsafe(map(costmap::FREE).data()), 0u);
  EXPECT_EQ(s.unsafe(map(costmap::UNKNOWN).data()), 0u);  // unknown is the policy's call
}

TEST(Shield, TurningInPlaceIsAlwaysAllowed) {
  const ActionShield s = shield();
  const auto all = map(costmap::OBSTACLE);
  EXPECT_EQ(s.unsafe(all.data()), speedBits(1) | speedBits(2) | speedBits(3));
  for (int a = 0; a < 7; ++a) EXPECT_EQ(s.cellCount(a), 0u);
}

// A cell 0.5-0.6 m ahead (row 24, column 29: y in [0, 0.1)). With R = 0.30 m and 0.4 s:
// 0.6 m/s ends 0.24 m on (0.26 m from the cell, every ω: the arcs end 0.235-0.240 m ahead,
// at most 0.043 m aside), 0.4 m/s ends 0.16 m on (0.34 m away): only the fastest seven.
TEST(Shield, ACellAheadVetoesTheSpeedsThatReachIt) {
  const ActionShield s = shield();
  auto m = map();
  m[24 * kN + 29] = costmap::OBSTACLE;
  EXPECT_EQ(s.unsafe(m.data()), speedBits(3));
  // 0.2 s: 0.6 m/s ends 0.12 m on, 0.38 m from the cell: allowed.
  EXPECT_EQ(shield(0.2).unsafe(m.data()), 0u);
  // One row nearer (0.4-0.5 m): 0.4 m/s (0.24 m from it) is vetoed as well, 0.2 m/s (0.32) not.
  auto near = map();
  near[25 * kN + 29] = costmap::OBSTACLE;
  EXPECT_EQ(s.unsafe(near.data()), speedBits(2) | speedBits(3));
}

TEST(Shield, MovingAwayFromAnObstacleIsAllowed) {
  const ActionShield s = shield();
  auto m = map();
  m[33 * kN + 29] = costmap::OBSTACLE;  // 0.3-0.4 m behind: already within R, every move forward goes away
  m[33 * kN + 30] = costmap::OBSTACLE;
  EXPECT_EQ(s.unsafe(m.data()), 0u);
}

TEST(Shield, ACellAheadLeftVetoesTurningTowardIt) {
  const ActionShield s = shield(1.0, 0.05);
  auto m = map();
  // x in [0.3, 0.4), y in [0.3, 0.4) (row 26, column 26): 0.42 m from the robot now.
  m[26 * kN + 26] = costmap::OBSTACLE;
  const std::uint32_t u = s.unsafe(m.data());
  // (0.6, +0.9): circle of radius 0.667 about (0, 0.667); after 0.5 s at (0.290, 0.066),
  // 0.234 m from the cell. (0.4, +0.9): radius 0.444; after 1 s at (0.348, 0.168), 0.132 m.
  EXPECT_TRUE(u & (1u << sim::actionIndex(0.6, 0.9)));
  EXPECT_TRUE(u & (1u << sim::actionIndex(0.4, 0.9)));
  // The mirrored right turns stay 0.34 m or more away.
  EXPECT_FALSE(u & (1u << sim::actionIndex(0.6, -0.9)));
  EXPECT_FALSE(u & (1u << sim::actionIndex(0.4, -0.9)));
}

TEST(Shield, BestIsTheHighestSafeValue) {
  std::vector<float> q(28, 0.0f);
  q[24] = 5.0f;
  q[17] = 3.0f;
  q[3] = 3.0f;
  EXPECT_EQ(ActionShield::best(q.data(), 0u), 24);
  EXPECT_EQ(ActionShield::best(q.data(), 1u << 24), 3);  // ties: the lowest index
  EXPECT_EQ(ActionShield::best(q.data(), 0x0FFFFFFFu), 24);  // all vetoed: plain argmax
}

TEST(Shield, ConfigIsChecked) {
  EXPECT_THROW(shield(0.0), Error);
  EXPECT_THROW(shield(0.4, -0.01), Error);
  EXPECT_THROW(ActionShield(ShieldConfig{}, costmap::CostmapConfig{}, -1.0), Error);
  EXPECT_THROW(ShieldConfig::fromYaml(YAML::Load("{horizon: 0.4, extra: 1}")), Error);
  const ShieldConfig c = ShieldConfig::fromYaml(YAML::Load("{enabled: true, margin: 0.1}"));
  EXPECT_TRUE(c.enabled);
  EXPECT_DOUBLE_EQ(c.margin_m, 0.1);
  EXPECT_DOUBLE_EQ(c.horizon_s, 0.4);
}

}  // namespace
}  // namespace drqn::nav
