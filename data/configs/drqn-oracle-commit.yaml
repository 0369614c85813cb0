# drqn-oracle-clone.yaml with the oracle's way planned on what the student's costmap has shown
# (oracle.route: seen) and an oracle that commits to the robot's turn where the other way round
# is nearly as good (oracle.commit: 0.1 m of score), so that its labels follow from the student's
# own input instead of flipping with the pose. One run of 1 000 000 steps on one thread gave
# data/models/drqn-commit.bin (docs/training.md, "A teacher that commits to a turn").
inherit: drqn-oracle-clone.yaml
oracle:
  route: seen
  commit: 0.1
train:
  total_env_steps: 1000000
  threads: 1
