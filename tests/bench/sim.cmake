drqn_bench(bench_sim SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim.cpp DEPS drqn::sim)
