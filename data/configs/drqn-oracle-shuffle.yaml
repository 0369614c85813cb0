# drqn-oracle-clone.yaml with the velocities of every training window shuffled across the
# minibatch (agent.velocity_shuffle: 1), so the student cannot copy its last turn (under the
# simulator's ideal kinematics v and ω are the previous action). Measured and not adopted: it
# learns faster while the oracle drives but swings from the start and collapses after the
# hand-over (docs/training.md, "Causal confusion: the velocities").
inherit: drqn-oracle-clone.yaml
agent:
  velocity_shuffle: 1
