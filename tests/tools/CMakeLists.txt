# End-to-end tests of the command-line drivers: each runs the real binary.
if(TARGET drqn-filter)
  drqn_test(test_tool_filter SOURCES test_filter.cpp DEPS drqn::pointcloud)
  target_compile_definitions(test_tool_filter PRIVATE DRQN_FILTER_EXE="$<TARGET_FILE:drqn-filter>")
  add_dependencies(test_tool_filter drqn-filter)
endif()
# drqn-sim record -> drqn-run: the replay reproduces the recorded actions.
if(TARGET drqn-run AND TARGET drqn-sim AND TARGET drqn_nav)
  drqn_test(test_tool_run SOURCES test_run.cpp DEPS drqn::nav opencv_videoio)
  target_compile_definitions(test_tool_run PRIVATE DRQN_RUN_EXE="$<TARGET_FILE:drqn-run>"
                                                   DRQN_SIM_EXE="$<TARGET_FILE:drqn-sim>")
  add_dependencies(test_tool_run drqn-run drqn-sim)
endif()
