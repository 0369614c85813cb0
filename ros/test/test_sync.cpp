// The node's odometry conversions, odometry pairing and update pacing, without a roscore.
#include "drqn_ros/conversions.hpp"
#include "drqn_ros/sync.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace drqn::rosnode {
namespace {

Odometry at(double stamp, double x = 0.0) {
  Odometry o;
  o.stamp = stamp;
  o.x = x;
  return o;
}

TEST(OdometryMsg, RoundTrip) {
  Odometry o;
  o.x = 1.25;
  o.y = -3.5;
  o.yaw = 2.75;
  o.v = 0.4;
  o.omega = -0.3;
  o.stamp = 1234.5;
  const nav_msgs::Odometry msg = odometryToMsg(o, "odom", "base_link");
  EXPECT_EQ(msg.header.frame_id, "odom");
  EXPECT_EQ(msg.child_frame_id, "base_link");
  EXPECT_EQ(msg.header.stamp, ros::Time(1234, 500000000));
  EXPECT_EQ(msg.twist.twist.linear.y, 0.0);
  const Odometry back = odometryFromMsg(msg);
  EXPECT_EQ(back.x, 1.25);
  EXPECT_EQ(back.y, -3.5);
  EXPECT_NEAR(back.yaw, 2.75, 1e-12);
  EXPECT_EQ(back.v, 0.4);
  EXPECT_EQ(back.omega, -0.3);
  EXPECT_EQ(back.stamp, 1234.5);
}

TEST(OdometryMsg, BadOrientationThrows) {
  nav_msgs::Odometry msg;
  msg.pose.pose.orientation.w = 0.0;  // all zero
  EXPECT_THROW(odometryFromMsg(msg), ConversionError);
}

TEST(GoalAndTwist, Fields) {
  geometry_msgs::PoseStamped p;
  p.pose.position.x = 4.5;
  p.pose.position.y = -1.0;
  p.pose.position.z = 9.0;
  const Goal g = goalFromMsg(p);
  EXPECT_EQ(g.x, 4.5);
  EXPECT_EQ(g.y, -1.0);
  const geometry_msgs::Twist t = twistFromCommand(Command{0.6, -0.9});
  EXPECT_EQ(t.linear.x, 0.6);
  EXPECT_EQ(t.angular.z, -0.9);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(t.linear.z, 0.0);
  EXPECT_EQ(t.angular.x, 0.0);
  EXPECT_EQ(t.angular.y, 0.0);
}

TEST(OdometryBuffer, ClosestByStampLaterOnTies) {
  OdometryBuffer buf(2.0);
  EXPECT_TRUE(buf.empty());
  buf.push(at(10.0, 1));
  buf.push(at(10.2, 2));
  buf.push(at(10.1, 3));  // out of order: inserted between
  ASSERT_EQ(buf.size(), 3u);
  EXPECT_EQ(buf.newestStamp(), 10.2);
  EXPECT_EQ(buf.closest(9.0).x, 1);    // before all
  EXPECT_EQ(buf.closest(10.04).x, 1);
  EXPECT_EQ(buf.closest(10.06).x, 3);
  EXPECT_EQ(buf.closest(10.1).x, 3);   // exact
  EXPECT_EQ(buf.closest(10.15).x, 2);  // halfway between 10.1 and 10.2 (10.15 is nearer 10.2 in binary)
  EXPECT_EQ(buf.closest(99.0).x, 2);   // after all
  buf.push(at(10.1, 4));               // same stamp replaces
  EXPECT_EQ(buf.size(), 3u);
  EXPECT_EQ(buf.closest(10.1).x, 4);
}

TEST(OdometryBuffer, ExactTieTakesTheLaterMessage) {
  OdometryBuffer buf(2.0);
  buf.push(at(1.0, 1));
  buf.push(at(2.0, 2));
  EXPECT_EQ(buf.closest(1.5).x, 2);
}

TEST(OdometryBuffer, KeepsTheHorizonAndRestartsOnAClockJump) {
  OdometryBuffer buf(1.0);
  for (int k = 0; k <= 20; ++k) buf.push(at(100.0 + 0.1 * k, k));  // 100.0 ... 102.0
  EXPECT_EQ(buf.size(), 11u);  // 101.0 ... 102.0 (stamps within 1 s of the newest)
  EXPECT_EQ(buf.closest(0.0).x, 10);
  buf.push(at(101.55, 99));  // inside the horizon: an ordinary late message
  EXPECT_EQ(buf.size(), 12u);
  buf.push(at(5.0, 7));  // 97 s back: the clock restarted
  EXPECT_EQ(buf.size(), 1u);
  EXPECT_EQ(buf.newestStamp(), 5.0);
}

TEST(UpdateGate, OneCloudPerPeriod) {
  UpdateGate gate(0.2, 0.02);
  // A 30 Hz camera with the first frame at t = 0: frames pass at 0, 0.2, 0.4, ... (the 6th
  // frame after each), within the tolerance.
  int passed = 0;
  double last_passed = -1.0;
  for (int k = 0; k <= 30; ++k) {
    const double t = k / 30.0;
    if (gate.accept(t)) {
      ++passed;
      if (last_passed >= 0.0) {
        EXPECT_NEAR(t - last_passed, 0.2, 1e-9) << "frame " << k;
      }
      last_passed = t;
    }
  }
  EXPECT_EQ(passed, 6);  // t = 0, 0.2, 0.4, 0.6, 0.8, 1.0
  EXPECT_TRUE(gate.accept(1.0 + 0.185));   // early by 15 ms: within the tolerance
  EXPECT_FALSE(gate.accept(1.185 + 0.1));  // half a period later: skipped
  EXPECT_TRUE(gate.accept(0.5));           // backwards: passed on for the Navigator to report
  EXPECT_FALSE(gate.accept(0.6));
  gate.reset();
  EXPECT_TRUE(gate.accept(0.6));
}

}  // namespace
}  // namespace drqn::rosnode
