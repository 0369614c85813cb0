/// @file robot.hpp  The differential-drive robot of the simulator: the perception module's
/// body, action table and unicycle kinematics (drqn/perception/robot.hpp), named in sim.
#pragma once

#include "drqn/perception/robot.hpp"
#include "drqn/sim/types.hpp"
#include "drqn/sim/world.hpp"

namespace drqn::sim {

using perception::actionIndex;
using perception::actionVelocity;
using perception::integrateUnicycle;
using perception::kAngularVelocities;
using perception::kLinearVelocities;
using perception::kNumActions;
using perception::RobotConfig;
using perception::Velocity;

}  // namespace drqn::sim
