# drqn_ros_node: the ROS 1 (Noetic) node around drqn::Navigator, and its tests.
# Built when roscpp and the message packages are found by pkg-config (Debian 12 packages them:
# libroscpp-dev, libsensor-msgs-dev, libgeometry-msgs-dev, libnav-msgs-dev). DRQN_ROS=ON makes
# a missing piece a configure error, AUTO skips the node with a message, OFF never looks.
pkg_check_modules(DRQN_ROS_PKGS QUIET IMPORTED_TARGET
                  roscpp std_msgs sensor_msgs geometry_msgs nav_msgs)
set(drqn_ros_missing "")
if(NOT DRQN_ROS_PKGS_FOUND)
  list(APPEND drqn_ros_missing "pkg-config modules roscpp std_msgs sensor_msgs geometry_msgs nav_msgs (Debian: libroscpp-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev)")
endif()
if(NOT TARGET drqn_deploy)
  list(APPEND drqn_ros_missing "the nav module's drqn::deploy (DRQN_ENABLE_MODULES=${DRQN_ENABLE_MODULES})")
endif()
if(drqn_ros_missing)
  list(JOIN drqn_ros_missing "; " drqn_ros_missing_text)
  if(DRQN_ROS STREQUAL "ON")
    message(FATAL_ERROR "DRQN_ROS=ON but the ROS node cannot be built, missing: ${drqn_ros_missing_text}")
  endif()
  message(STATUS "drqn_ros_node: not built (missing: ${drqn_ros_missing_text}); DRQN_ROS=ON makes this an error")
  return()
endif()
message(STATUS "drqn_ros_node: building against roscpp ${DRQN_ROS_PKGS_roscpp_VERSION}")

# The node's package layout, the one roslaunch resolves (catkin's): <prefix>/share/drqn_ros/
# holds package.xml and launch/, <prefix>/lib/drqn_ros/ the executable, and a .catkin marker at
# <prefix> lets catkin_find search <prefix>/lib. In the build tree the prefix is build/ros/devel
# (with share/drqn/models linked to data/models for the launch file's default model).
set(DRQN_ROS_DEVEL ${CMAKE_CURRENT_BINARY_DIR}/devel)
file(MAKE_DIRECTORY ${DRQN_ROS_DEVEL}/share/drqn_ros ${DRQN_ROS_DEVEL}/share/drqn)
file(TOUCH ${DRQN_ROS_DEVEL}/.catkin)
configure_file(package.xml ${DRQN_ROS_DEVEL}/share/drqn_ros/package.xml COPYONLY)
set(DRQN_ROS_LAUNCH_FILES launch/drqn_navigator.launch)
foreach(f IN LISTS DRQN_ROS_LAUNCH_FILES)
  configure_file(${f} ${DRQN_ROS_DEVEL}/share/drqn_ros/${f} COPYONLY)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data/models ${DRQN_ROS_DEVEL}/share/drqn/models SYMBOLIC)

# Conversions between ROS messages and the project's types, and the node's pairing and pacing
# logic (no roscore needed: unit-tested on their own). drqn::deploy: the node links no Bullet.
add_library(drqn_ros_conversions STATIC src/conversions.cpp src/sync.cpp)
target_include_directories(drqn_ros_conversions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(drqn_ros_conversions PUBLIC drqn::deploy PkgConfig::DRQN_ROS_PKGS)
drqn_warnings(drqn_ros_conversions)
drqn_sanitize(drqn_ros_conversions)

# The node. Baseline flags like every target that includes PCL headers.
add_executable(drqn_ros_node src/drqn_ros_node.cpp)
target_link_libraries(drqn_ros_node PRIVATE drqn_ros_conversions)
# Installed in <prefix>/lib/drqn_ros/: finds the shared drqn_rl in <prefix>/<libdir> wherever the
# prefix is (roslaunch starts it with no LD_LIBRARY_PATH of ours).
set_target_properties(drqn_ros_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${DRQN_ROS_DEVEL}/lib/drqn_ros
  INSTALL_RPATH "$ORIGIN/../../${CMAKE_INSTALL_LIBDIR}")
drqn_warnings(drqn_ros_node)
drqn_sanitize(drqn_ros_node)

# Installed in the same layout under the prefix (ros/README.md: how roslaunch finds it there).
install(TARGETS drqn_ros_node RUNTIME DESTINATION lib/drqn_ros)
install(FILES package.xml DESTINATION share/drqn_ros)
install(DIRECTORY launch DESTINATION share/drqn_ros)
install(FILES ${DRQN_ROS_DEVEL}/.catkin DESTINATION .)

if(DRQN_BUILD_TESTS)
  add_subdirectory(test)
endif()
