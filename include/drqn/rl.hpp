/// @file Umbrella header of the rl module (learning core on Eigen).
#pragma once

#include "drqn/rl/curriculum.hpp"
#include "drqn/rl/dqn_agent.hpp"
#include "drqn/rl/layers.hpp"
#include "drqn/rl/network.hpp"
#include "drqn/rl/observation.hpp"
#include "drqn/rl/optim.hpp"
#include "drqn/rl/policy.hpp"
#include "drqn/rl/ppo_agent.hpp"
#include "drqn/rl/replay.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/rl/tensor.hpp"
