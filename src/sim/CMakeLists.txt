# drqn::sim: Bullet world, raycast Kinect, scenarios, the Gym-style environment and pictures.
# Compiled for baseline x86-64 (it includes PCL headers through drqn::pointcloud).
# The sensing chain and the action table come from drqn::perception.
drqn_module(sim
  SOURCES camera.cpp env.cpp render.cpp scenario.cpp scenario_generate.cpp scenario_yaml.cpp types.cpp
          vector_env.cpp world.cpp
  PUBLIC_DEPS drqn::core drqn::pointcloud drqn::costmap drqn::perception PkgConfig::BULLET yaml-cpp opencv_core
              opencv_imgproc opencv_imgcodecs Threads::Threads)
