/// @file sim.hpp  Umbrella header of the sim module.
#pragma once

#include "drqn/sim/camera.hpp"
#include "drqn/sim/env.hpp"
#include "drqn/sim/render.hpp"
#include "drqn/sim/robot.hpp"
#include "drqn/sim/scenario.hpp"
#include "drqn/sim/types.hpp"
#include "drqn/sim/vector_env.hpp"
#include "drqn/sim/world.hpp"
