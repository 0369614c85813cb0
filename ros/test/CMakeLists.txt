# Tests of the ROS node, all labelled `ros` (never `unit`: the sanitizer job leaves them out).
drqn_test(test_ros_conversions SOURCES test_conversions.cpp DEPS drqn_ros_conversions LABELS ros)
