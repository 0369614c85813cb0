drqn_test(test_core SOURCES test_files.cpp DEPS drqn::core)
