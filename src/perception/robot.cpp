/// @file robot.cpp  Action table and unicycle kinematics.
#include "drqn/perception/robot.hpp"
#include "drqn/core/math.hpp"

#include <cmath>
#include <string>

namespace drqn::perception {

using core::Pose2D;

Velocity actionVelocity(int action) {
  if (action < 0 || action >= kNumActions) {
    throw Error("action: index " + std::to_string(action) + " outside [0, 27]");
  }
  return {kLinearVelocities[static_cast<std::size_t>(action / 7)],
          kAngularVelocities[static_cast<std::size_t>(action % 7)]};
}

int actionIndex(double v_mps, double w_radps) {
  for (int a = 0; a < kNumActions; ++a) {
    const Velocity vel = actionVelocity(a);
    if (std::abs(vel.v_mps - v_mps) < 1e-9 && std::abs(vel.w_radps - w_radps) < 1e-9) return a;
  }
  throw Error("action: no action has v = " + std::to_string(v_mps) +
              " m/s, w = " + std::to_string(w_radps) + " rad/s");
}

Pose2D integrateUnicycle(const Pose2D& pose, const Velocity& velocity, double dt_s) {
  const double v = velocity.v_mps, w = velocity.w_radps;
  const double th = pose.yaw_rad;
  Pose2D out = pose;
  if (std::abs(w) < 1e-12) {
    out.x_m += v * std::cos(th) * dt_s;
    out.y_m += v * std::sin(th) * dt_s;
  } else {
    const double th1 = th + w * dt_s;
    out.x_m += v / w * (std::sin(th1) - std::sin(th));
    out.y_m += -v / w * (std::cos(th1) - std::cos(th));
  }
  out.yaw_rad = core::wrapAngle(th + w * dt_s);
  return out;
}

}  // namespace drqn::perception
