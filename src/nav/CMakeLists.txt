# drqn::nav: what connects the simulator and the learning core — driving policies, evaluation
# with the paper's metrics, the training loop. Baseline flags (it includes PCL through sim).
drqn_module(nav
  SOURCES policy.cpp scan.cpp collision.cpp dwa.cpp waypoint.cpp evaluate.cpp plot.cpp train_config.cpp trainer.cpp navigator.cpp recording.cpp shield.cpp recovery.cpp
  PUBLIC_DEPS drqn::sim drqn::rl)
