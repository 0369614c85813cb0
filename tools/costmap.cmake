drqn_tool(drqn-costmap SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-costmap.cpp DEPS drqn::costmap yaml-cpp)
