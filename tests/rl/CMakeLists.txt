drqn_test(test_rl
  SOURCES
    test_layers.cpp
    test_network.cpp
    test_replay.cpp
    test_agent.cpp
    test_curriculum.cpp
    test_ppo.cpp
    test_threads.cpp
  DEPS drqn::rl)

# Separate executable: it interposes malloc & co. to count allocations of the action path.
drqn_test(test_rl_alloc SOURCES test_alloc.cpp DEPS drqn::rl)
