drqn_test(test_rl
  SOURCES
    test_layers.cpp
    test_network.cpp
  DEPS drqn::rl)
