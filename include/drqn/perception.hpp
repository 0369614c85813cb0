/// @file perception.hpp  Umbrella header of the perception module.
#pragma once

#include "drqn/perception/error.hpp"
#include "drqn/perception/perception.hpp"
#include "drqn/perception/robot.hpp"
