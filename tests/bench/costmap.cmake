drqn_bench(bench_costmap SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_costmap.cpp DEPS drqn::costmap)
