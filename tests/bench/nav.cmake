drqn_bench(bench_nav SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_nav.cpp DEPS drqn::nav)
