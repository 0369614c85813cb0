drqn_bench(bench_rl SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_rl.cpp DEPS drqn::rl)
