/// @file test_world.cpp  Kinematics, collision at full height, clearance, ray casts against
/// Bullet, moving obstacles.
#include "drqn/sim/robot.hpp"
#include "drqn/sim/world.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace drqn::sim;
using drqn::sim::test::boxAt;
using drqn::sim::test::cylinderAt;
using drqn::sim::test::emptyArena;
using drqn::sim::test::roundTableAt;

TEST(Robot, ActionTable) {
  EXPECT_EQ(actionVelocity(0).v_mps, 0.0);
  EXPECT_EQ(actionVelocity(0).w_radps, -0.9);
  EXPECT_EQ(actionVelocity(27).v_mps, 0.6);
  EXPECT_EQ(actionVelocity(27).w_radps, 0.9);
  EXPECT_EQ(actionVelocity(24).v_mps, 0.6);
  EXPECT_EQ(actionVelocity(24).w_radps, 0.0);
  EXPECT_EQ(actionVelocity(10).v_mps, 0.2);
  EXPECT_EQ(actionVelocity(10).w_radps, 0.0);
  for (int a = 0; a < kNumActions; ++a) {
    const Velocity v = actionVelocity(a);
    EXPECT_GE(v.v_mps, 0.0);
    EXPECT_EQ(actionIndex(v.v_mps, v.w_radps), a);
  }
  EXPECT_THROW(actionVelocity(28), Error);
  EXPECT_THROW(actionVelocity(-1), Error);
}

TEST(Robot, StraightMotionClosedForm) {
  const Pose2D p0{1.0, -2.0, 0.7};
  const Pose2D p = integrateUnicycle(p0, {0.6, 0.0}, 0.2);
  EXPECT_NEAR(p.x_m, 1.0 + 0.12 * std::cos(0.7), 1e-12);
  EXPECT_NEAR(p.y_m, -2.0 + 0.12 * std::sin(0.7), 1e-12);
  EXPECT_NEAR(p.yaw_rad, 0.7, 1e-12);
}

TEST(Robot, TurningMotionMatchesArcAndFineIntegration) {
  const Pose2D p0{0.5, 0.25, -0.3};
  const Velocity v{0.4, 0.9};
  const double dt = 0.2;
  const Pose2D p = integrateUnicycle(p0, v, dt);
  // Closed form: centre of the arc and the swept angle.
  const double R = v.v_mps / v.w_radps;
  const double cx = p0.x_m - R * std::sin(p0.yaw_rad), cy = p0.y_m + R * std::cos(p0.yaw_rad);
  const double th = p0.yaw_rad + v.w_radps * dt;
  EXPECT_NEAR(p.x_m, cx + R * std::sin(th), 1e-12);
  EXPECT_NEAR(p.y_m, cy - R * std::cos(th), 1e-12);
  EXPECT_NEAR(p.yaw_rad, th, 1e-12);
  // An independent check: fine explicit integration.
  double x = p0.x_m, y = p0.y_m, yaw = p0.yaw_rad;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double h = dt / n;
    const double ym = yaw + 0.5 * v.w_radps * h;
    x += v.v_mps * std::cos(ym) * h;
    y += v.v_mps * std::sin(ym) * h;
    yaw += v.w_radps * h;
  }
  EXPECT_NEAR(p.x_m, x, 1e-9);
  EXPECT_NEAR(p.y_m, y, 1e-9);
  // A full circle returns to the start.
  Pose2D q = p0;
  const double period = 2.0 * 3.14159265358979323846 / 0.9;
  q = integrateUnicycle(q, {0.6, 0.9}, period);
  EXPECT_NEAR(q.x_m, p0.x_m, 1e-9);
  EXPECT_NEAR(q.y_m, p0.y_m, 1e-9);
}

TEST(World, TableTopHitsRobotWhoseLegIsOutOfReach) {
  Scenario s = emptyArena();
  s.obstacles.push_back(roundTableAt(0.0, 0.0, 0.5, 0.75));  // foot radius 0.04
  World w(s);
  // Centre 0.6 m from the foot: the foot is 0.31 m beyond the robot's surface, the top
  // (radius 0.5) reaches 0.15 m into the robot's cylinder at 0.72-0.75 m height.
  const Pose2D under{0.6, 0.0, 0.0};
  EXPECT_TRUE(w.collides(under));
  EXPECT_TRUE(w.collidesAnalytic(under));
  // Beside the table, outside the top.
  const Pose2D beside{0.8, 0.0, 0.0};
  EXPECT_FALSE(w.collides(beside));
  EXPECT_FALSE(w.collidesAnalytic(beside));
  EXPECT_NEAR(w.clearance(beside), 0.8 - 0.25 - 0.5, 1e-12);
}

TEST(World, NoCollisionBesideALegUnderNothing) {
  Scenario s = emptyArena();
  ObstacleSpec desk;
  desk.type = ObstacleType::Desk;
  desk.size_x_m = 1.2;
  desk.size_y_m = 0.7;
  desk.height_m = 0.75;
  s.obstacles.push_back(desk);
  World w(s);
  // Desk top spans x in [-0.6, 0.6]; legs at x = +-0.545. Beside the desk's short side.
  EXPECT_FALSE(w.collides({0.6 + 0.26, 0.0, 0.0}));
  EXPECT_TRUE(w.collides({0.6 + 0.24, 0.0, 0.0}));
  // A shelf slab above the robot's head does not collide; lowered into the robot it does.
  Scenario s2 = emptyArena();
  s2.obstacles.push_back(boxAt(0.0, 0.0, 1.0, 1.0, 0.1, 1.40));
  World w2(s2);
  EXPECT_FALSE(w2.collides({0.0, 0.0, 0.0}));
  EXPECT_FALSE(w2.collidesAnalytic({0.0, 0.0, 0.0}));
  EXPECT_NEAR(w2.clearance({0.0, 0.0, 0.0}), 0.05, 1e-12);
  s2.obstacles[0].z_m = 1.30;
  World w3(s2);
  EXPECT_TRUE(w3.collides({0.0, 0.0, 0.0}));
  EXPECT_TRUE(w3.collidesAnalytic({0.0, 0.0, 0.0}));
  EXPECT_EQ(w3.clearance({0.0, 0.0, 0.0}), 0.0);
}

TEST(World, LowStepCollides) {
  Scenario s = emptyArena();
  ObstacleSpec step;
  step.type = ObstacleType::Step;
  step.x_m = 1.0;
  step.size_x_m = 0.5;
  step.size_y_m = 0.5;
  step.height_m = 0.06;
  s.obstacles.push_back(step);
  World w(s);
  EXPECT_TRUE(w.collides({0.6, 0.0, 0.0}));   // front of the robot at 0.85 > 0.75
  EXPECT_FALSE(w.collides({0.45, 0.0, 0.0}));  // 0.05 m short
}

TEST(World, ClearanceIsExact) {
  Scenario s = emptyArena();
  s.obstacles.push_back(cylinderAt(0.0, 0.0, 0.2, 1.0));
  s.obstacles.push_back(boxAt(0.0, 3.0, 1.0, 1.0, 0.1, 1.5));  // slab 1.5-1.6 m, above the robot
  World w(s);
  EXPECT_NEAR(w.clearance({1.0, 0.0, 0.0}), 1.0 - 0.2 - 0.25, 1e-12);
  // Under the slab: vertical gap 0.15 m.
  EXPECT_NEAR(w.clearance({0.0, 3.0, 0.0}), 0.15, 1e-12);
  // Beside the slab: horizontal gap 0.3 m from the robot's surface, vertical 0.15 m.
  EXPECT_NEAR(w.clearance({0.5 + 0.25 + 0.3, 3.0, 0.0}), std::hypot(0.3, 0.15), 1e-12);
  // Walls count: a robot 0.5 m from the wall of a 4 m arena with nothing else.
  Scenario s2 = emptyArena(4.0);
  World w2(s2);
  EXPECT_NEAR(w2.clearance({1.5, 0.0, 0.0}), 0.25, 1e-12);
}

TEST(World, BulletContactAgreesWithClosedForm) {
  Scenario s = emptyArena(6.0);
  s.obstacles.push_back(boxAt(1.0, 1.0, 0.6, 0.4, 0.8));
  s.obstacles.back().yaw_deg = 30.0;
  s.obstacles.push_back(cylinderAt(-1.0, 0.5, 0.3, 1.2));
  s.obstacles.push_back(roundTableAt(0.5, -1.5, 0.45, 0.74));
  ObstacleSpec shelf;
  shelf.type = ObstacleType::Shelf;
  shelf.x_m = -1.2;
  shelf.y_m = -1.2;
  shelf.size_x_m = 1.2;
  shelf.size_y_m = 0.45;
  shelf.height_m = 1.0;
  shelf.yaw_deg = -20.0;
  s.obstacles.push_back(shelf);
  World w(s);
  Rng rng(7);
  int checked = 0, hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2D p{rng.uniform(-2.7, 2.7), rng.uniform(-2.7, 2.7), rng.uniform(-3.0, 3.0)};
    double gap = 1e9;  // distance of the robot's surface to the nearest footprint boundary
    for (const Primitive& q : w.primitives()) gap = std::min(gap, std::abs(q.footprintDistance(p.x_m, p.y_m) - 0.25));
    if (gap < 0.005) continue;
    ++checked;
    const bool analytic = w.collidesAnalytic(p);
    hits += analytic;
    EXPECT_EQ(w.collides(p), analytic) << "seed 7, pose " << p.x_m << ", " << p.y_m;
    EXPECT_EQ(analytic, w.clearance(p) == 0.0);
  }
  EXPECT_GT(checked, 2000);
  EXPECT_GT(hits, 200);
}

TEST(World, AnalyticRaysMatchBulletRayTest) {
  Scenario s = emptyArena(6.0);
  s.obstacles.push_back(boxAt(1.5, 0.5, 0.6, 0.4, 0.8));
  s.obstacles.back().yaw_deg = 25.0;
  s.obstacles.push_back(cylinderAt(2.0, -0.8, 0.3, 1.2));
  s.obstacles.push_back(roundTableAt(-1.5, 1.0, 0.45, 0.74));
  World w(s);
  Rng rng(11);
  // Bullet's convex ray cast (GJK, float) is the reference; it is exact to ~1e-4 m on box
  // faces but errs by millimetres on cylinder sides and misses some grazing hits.
  int hits = 0, rays = 0, hit_agree = 0, close = 0;
  std::vector<double> errors;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d o(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5), rng.uniform(0.1, 1.3));
    const double a = rng.uniform(-3.14, 3.14), e = rng.uniform(-0.6, 0.3);
    const Eigen::Vector3d d(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
    const double L = 8.0;
    bool inside = false;
    for (const Primitive& p : w.primitives()) {
      inside = inside || (p.footprintDistance(o.x(), o.y()) == 0.0 && o.z() >= p.z_min_m && o.z() <= p.z_max_m);
    }
    if (inside) continue;
    ++rays;
    RayHit hit;
    const bool ok = w.raycast(o, d, L, hit);
    const double f = w.rayTestBullet(o, o + L * d);
    hit_agree += ok == (f >= 0.0);
    if (ok && f >= 0.0) {
      ++hits;
      const double err = std::abs(hit.t - f * L);
      errors.push_back(err);
      close += err < 0.01;
    }
  }
  ASSERT_GT(hits, 2000);
  std::sort(errors.begin(), errors.end());
  EXPECT_GE(hit_agree, static_cast<int>(0.995 * rays));
  EXPECT_GE(close, static_cast<int>(0.99 * hits));
  EXPECT_LT(errors[errors.size() / 2], 2e-4);
}

TEST(World, MovingObstacleFollowsItsLoop) {
  Scenario s = emptyArena();
  s.obstacles.push_back(cylinderAt(0.0, 2.0, 0.2, 1.0));
  s.obstacles.back().motion.waypoints = {{2.0, 2.0}};
  s.obstacles.back().motion.speed_mps = 0.5;
  World w(s);
  ASSERT_TRUE(w.hasMovingObstacles());
  const Primitive& p = w.primitives().back();
  w.setTime(2.0);  // 1 m along
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  w.setTime(4.0);  // at the waypoint
  EXPECT_NEAR(p.x_m, 2.0, 1e-12);
  w.setTime(6.0);  // on the way back
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_TRUE(w.collides({1.0, 2.0, 0.0}));
  w.setTime(0.0);
  EXPECT_FALSE(w.collides({1.0, 2.0, 0.0}));
  EXPECT_TRUE(w.collides({0.3, 2.0, 0.0}));
}

TEST(Rng, NormalDeviatesHaveUnitMomentsAndTails) {
  Rng rng(2024);
  const int n = 400000;
  double s1 = 0.0, s2 = 0.0, s4 = 0.0;
  int beyond2 = 0, beyond35 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    beyond2 += std::abs(x) > 2.0;
    beyond35 += std::abs(x) > 3.5;
  }
  EXPECT_NEAR(s1 / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(s4 / n, 3.0, 0.06);
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.002);      // P(|x| > 2)
  EXPECT_NEAR(static_cast<double>(beyond35) / n, 4.65e-4, 1.5e-4);   // the ziggurat's tail
}
