drqn_test(test_core SOURCES test_files.cpp DEPS drqn::core)
drqn_test(test_core_yaml SOURCES test_yaml.cpp DEPS drqn::core yaml-cpp)
