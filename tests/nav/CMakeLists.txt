drqn_test(test_nav SOURCES test_evaluate.cpp DEPS drqn::nav)
# Training runs of seconds to a minute: outside the sanitizer job's unit label.
drqn_test(test_nav_train SOURCES test_trainer.cpp DEPS drqn::nav LABELS slow)
