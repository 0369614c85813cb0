/// @file pointcloud.hpp  Umbrella header of the pointcloud module.
#pragma once

#include "drqn/pointcloud/camera.hpp"
#include "drqn/pointcloud/io.hpp"
#include "drqn/pointcloud/outlier_removal.hpp"
#include "drqn/pointcloud/pipeline.hpp"
#include "drqn/pointcloud/radius_count.hpp"
#include "drqn/pointcloud/reference.hpp"
#include "drqn/pointcloud/types.hpp"
#include "drqn/pointcloud/voxel_grid.hpp"
