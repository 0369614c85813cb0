# drqn-oracle-clone.yaml with the velocities of every training window shuffled across the
# minibatch (agent.velocity_shuffle: 1): under the simulator's ideal kinematics v and ω are the
# previous action, and once the student drives, the oracle's labels on its states correct its
# last turn, so a student that reads its last turn learns to undo it and swings left and right
# in place (docs/training.md, "Causal confusion: the velocities").
inherit: drqn-oracle-clone.yaml
agent:
  velocity_shuffle: 1
