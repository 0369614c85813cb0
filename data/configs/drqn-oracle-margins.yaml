# drqn-oracle-commit.yaml with each action's margin in the large-margin loss graded by the
# oracle's scores (oracle.margin_scale: 0.3 m): none for the label, the whole agent.margin for an
# action whose held path is not clear, the score's excess over the label's over 0.3 m for the
# rest. One run of 1 000 000 steps on one thread gave data/models/drqn.bin, its best held-out
# evaluation at 800k steps (docs/training.md, "Margins graded by the oracle's scores").
inherit: drqn-oracle-commit.yaml
oracle:
  margin_scale: 0.3
