drqn_tool(drqn-eval SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-eval.cpp DEPS drqn::nav yaml-cpp)
drqn_tool(drqn-train SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-train.cpp DEPS drqn::nav yaml-cpp)
drqn_tool(drqn-plot SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-plot.cpp DEPS drqn::nav)
drqn_tool(drqn-run SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/drqn-run.cpp DEPS drqn::nav opencv_videoio)
