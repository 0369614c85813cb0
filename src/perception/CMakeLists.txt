# drqn::perception: the sensing chain of one robot (camera frame -> filters -> costmap ->
# observation frames) and the action table; what the simulator and a real robot share.
# No Bullet. Compiled for baseline x86-64 (it includes PCL headers).
drqn_module(perception
  SOURCES perception.cpp robot.cpp
  PUBLIC_DEPS drqn::core drqn::pointcloud drqn::costmap)
