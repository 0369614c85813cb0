/// @file costmap.hpp  Umbrella header of the costmap module.
#pragma once

#include "drqn/costmap/costmap.hpp"
#include "drqn/costmap/frame_stack.hpp"
#include "drqn/costmap/render.hpp"
#include "drqn/costmap/types.hpp"
