drqn_test(test_rl
  SOURCES
    test_layers.cpp
    test_network.cpp
    test_replay.cpp
    test_agent.cpp
  DEPS drqn::rl)
