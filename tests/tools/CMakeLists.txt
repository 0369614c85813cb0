# End-to-end tests of the command-line drivers: each runs the real binary.
if(TARGET drqn-filter)
  drqn_test(test_tool_filter SOURCES test_filter.cpp DEPS drqn::pointcloud)
  target_compile_definitions(test_tool_filter PRIVATE DRQN_FILTER_EXE="$<TARGET_FILE:drqn-filter>")
  add_dependencies(test_tool_filter drqn-filter)
endif()
