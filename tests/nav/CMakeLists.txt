drqn_test(test_nav SOURCES test_evaluate.cpp DEPS drqn::nav)
