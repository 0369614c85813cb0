drqn_test(test_costmap
  SOURCES test_marking.cpp test_clearing.cpp test_rolling.cpp test_api.cpp test_golden.cpp test_slice.cpp
  DEPS drqn::costmap yaml-cpp)
if(TARGET drqn-costmap)
  # The golden-image and bad-input tests run the driver too.
  add_dependencies(test_costmap drqn-costmap)
  target_compile_definitions(test_costmap PRIVATE DRQN_COSTMAP_TOOL="$<TARGET_FILE:drqn-costmap>")
endif()
