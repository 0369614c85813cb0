/// @file robot.hpp  The differential-drive robot: its body, the 28 discrete actions and ideal
/// unicycle kinematics over the control period.
#pragma once

#include "drqn/core/pose.hpp"
#include "drqn/perception/error.hpp"

#include <array>

namespace drqn::perception {

/// The robot as a vertical cylinder standing on the floor.
struct RobotBody {
  double radius_m = 0.25;
  double height_m = 1.35;
};

/// Robot parameters (docs/design.md defaults).
struct RobotConfig {
  RobotBody body;          ///< radius 0.25 m, height 1.35 m
  double period_s = 0.2;   ///< control period
};

/// Number of discrete actions: 4 linear x 7 angular velocities.
inline constexpr int kNumActions = 28;
/// Linear velocities, m/s (index i_v). No reversing.
inline constexpr std::array<double, 4> kLinearVelocities = {0.0, 0.2, 0.4, 0.6};
/// Angular velocities, rad/s (index i_w), counter-clockwise positive.
inline constexpr std::array<double, 7> kAngularVelocities = {-0.9, -0.6, -0.3, 0.0,
                                                             0.3,  0.6,  0.9};

/// A velocity command.
struct Velocity {
  double v_mps = 0.0;
  double w_radps = 0.0;
};

/// Velocity of action a = 7*i_v + i_w (0 = (0, -0.9), 27 = (0.6, 0.9)). Throws Error if a is
/// outside [0, 27].
Velocity actionVelocity(int action);
/// Inverse of actionVelocity for exact table values; throws Error for any other pair.
int actionIndex(double v_mps, double w_radps);

/// Closed-form unicycle motion over dt_s with constant (v, w): a straight line for w = 0,
/// otherwise an arc of radius v/w. The heading is wrapped to [-pi, pi).
core::Pose2D integrateUnicycle(const core::Pose2D& pose, const Velocity& velocity, double dt_s);

}  // namespace drqn::perception
