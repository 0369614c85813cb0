drqn_bench(bench_pointcloud SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_pointcloud.cpp DEPS drqn::pointcloud)
