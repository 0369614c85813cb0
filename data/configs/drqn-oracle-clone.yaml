# drqn-oracle-imitate.yaml with the TD loss off (agent.td_weight: 0): the update is the
# large-margin loss alone on the oracle's labels, behaviour cloning under DAgger, so that the
# student's own returns cannot make a turn in place that runs out the clock look better than the
# teacher's way (docs/training.md, "A quarter of the replay ratio, the margin first").
inherit: drqn-oracle-imitate.yaml
agent:
  td_weight: 0
