drqn_tool(drqn-sim SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-sim.cpp DEPS drqn::sim yaml-cpp)
# `drqn-sim record` drives the episode with nav's policies and writes the Navigator's config.
if(TARGET drqn_nav)
  target_link_libraries(drqn-sim PRIVATE drqn::nav)
  target_compile_definitions(drqn-sim PRIVATE DRQN_SIM_WITH_NAV=1)
endif()
