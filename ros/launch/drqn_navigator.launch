<?xml version="1.0"?>
<!-- drqn_ros_node: the DRQN Navigator on a depth camera's PointCloud2, odometry and a goal.
     roslaunch drqn_ros drqn_navigator.launch [model:=FILE.bin] [config:=FILE.yaml] [cloud_topic:=...]
     The default model is the shipped one (share/drqn/models/ beside share/drqn_ros/). -->
<launch>
  <arg name="model" default="$(find drqn_ros)/../drqn/models/drqn.bin"
       doc="trained model file (docs/model-format.md)"/>
  <arg name="config" default=""
       doc="Navigator YAML (camera intrinsics and mount, robot, filters, costmap, limits); empty: the defaults, a Kinect v1 at 640x480, 0.60 m up, pitched down 5 degrees, the outlier rescue 2, controller: model (docs/controller.md)"/>
  <arg name="controller" default=""
       doc="none | hybrid | model | FILE.yaml (docs/controller.md); empty: the config's controller"/>
  <arg name="cloud_topic" default="camera/depth/points"
       doc="sensor_msgs/PointCloud2 in the camera's optical frame"/>
  <arg name="odom_topic" default="odom" doc="nav_msgs/Odometry"/>
  <arg name="goal_topic" default="move_base_simple/goal"
       doc="geometry_msgs/PoseStamped in the odometry frame"/>
  <arg name="cmd_vel_topic" default="cmd_vel" doc="geometry_msgs/Twist published"/>
  <arg name="update_period" default="-1"
       doc="seconds between Navigator updates; -1 takes the control period of the config"/>
  <arg name="odom_wait" default="0.1"
       doc="wall seconds a cloud waits for odometry at or after its stamp"/>
  <arg name="stale_after" default="0.5"
       doc="wall seconds without a cloud after which a moving robot is stopped (status no_cloud); 0: off"/>
  <arg name="output" default="screen"/>

  <node pkg="drqn_ros" type="drqn_ros_node" name="drqn_navigator" output="$(arg output)"
        required="true">
    <param name="model" value="$(arg model)"/>
    <param name="config" value="$(arg config)"/>
    <param name="controller" value="$(arg controller)"/>
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="goal_topic" value="$(arg goal_topic)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <param name="update_period" type="double" value="$(arg update_period)"/>
    <param name="odom_wait" type="double" value="$(arg odom_wait)"/>
    <param name="stale_after" type="double" value="$(arg stale_after)"/>
  </node>
</launch>
