# Tests of the ROS node, all labelled `ros` (never `unit`: the sanitizer job leaves them out).
drqn_test(test_ros_conversions SOURCES test_conversions.cpp test_sync.cpp DEPS drqn_ros_conversions
          LABELS ros)

# The node against a real roscore (started by the test on a private port). Needs roscore and
# roslaunch (Debian: python3-roslaunch, which brings python3-rosmaster, and rosout).
find_program(DRQN_ROSCORE_EXE roscore)
find_program(DRQN_ROSLAUNCH_EXE roslaunch)
if(NOT DRQN_ROSCORE_EXE OR NOT DRQN_ROSLAUNCH_EXE)
  message(STATUS "test_ros_node: not built (roscore or roslaunch not found; Debian: python3-roslaunch rosout)")
  return()
endif()
add_executable(test_ros_node test_node.cpp)
target_link_libraries(test_ros_node PRIVATE drqn_ros_conversions drqn::nav GTest::gtest GTest::gtest_main)
target_compile_definitions(test_ros_node PRIVATE
  DRQN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DRQN_ROS_NODE_EXE="$<TARGET_FILE:drqn_ros_node>"
  DRQN_ROS_DEVEL_DIR="${DRQN_ROS_DEVEL}"
  DRQN_ROSCORE_EXE="${DRQN_ROSCORE_EXE}"
  DRQN_ROSLAUNCH_EXE="${DRQN_ROSLAUNCH_EXE}")
drqn_warnings(test_ros_node)
drqn_sanitize(test_ros_node)
add_dependencies(test_ros_node drqn_ros_node)
# One process (and one roscore) per test case; each bounds its own waits well below TIMEOUT.
gtest_discover_tests(test_ros_node WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                     PROPERTIES LABELS ros TIMEOUT 180 DISCOVERY_TIMEOUT 60)
