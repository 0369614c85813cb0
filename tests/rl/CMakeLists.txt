drqn_test(test_rl
  SOURCES
    test_layers.cpp
  DEPS drqn::rl)
