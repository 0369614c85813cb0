drqn_tool(drqn-eval SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-eval.cpp DEPS drqn::nav yaml-cpp)
