<?xml version="1.0"?>
<package format="2">
  <name>drqn_ros</name>
  <version>0.1.0</version>
  <description>
    ROS 1 node around drqn::Navigator: DRQN-based 3D obstacle avoidance from a narrow depth
    camera. Subscribes to a PointCloud2 in the camera's optical frame, odometry and a goal;
    publishes cmd_vel and the local costmap (OccupancyGrid and Image).
  </description>
  <maintainer email="maintainers@users.noreply.drqn.example">the drqn authors</maintainer>
  <license>BSD-3-Clause</license>

  <!-- Built by the drqn CMake project (not catkin); the dependencies are Debian's ROS packages. -->
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>roslaunch</exec_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
