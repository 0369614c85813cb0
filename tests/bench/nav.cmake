drqn_bench(bench_nav SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_nav.cpp DEPS drqn::nav)
drqn_bench(bench_scale_out SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_scale_out.cpp DEPS drqn::nav)
