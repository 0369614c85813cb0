drqn_tool(drqn-filter SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-filter.cpp DEPS drqn::pointcloud yaml-cpp)
drqn_tool(drqn-make-sample SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-make-sample.cpp DEPS drqn::pointcloud)
