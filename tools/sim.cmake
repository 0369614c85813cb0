drqn_tool(drqn-sim SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-sim.cpp DEPS drqn::sim yaml-cpp)
