# drqn::sim: Bullet world, raycast Kinect, scenarios, the Gym-style environment and pictures.
# Compiled for baseline x86-64 (it includes PCL headers through drqn::pointcloud).
set(DRQN_SIM_SOURCES
  camera.cpp io_detail.cpp robot.cpp render.cpp scenario.cpp scenario_generate.cpp scenario_yaml.cpp types.cpp world.cpp)
set(DRQN_SIM_DEPS drqn::core drqn::pointcloud PkgConfig::BULLET yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
if(TARGET drqn_costmap)
  list(APPEND DRQN_SIM_SOURCES env.cpp perception.cpp vector_env.cpp)
  list(APPEND DRQN_SIM_DEPS drqn::costmap)
endif()
drqn_module(sim SOURCES ${DRQN_SIM_SOURCES} PUBLIC_DEPS ${DRQN_SIM_DEPS})
