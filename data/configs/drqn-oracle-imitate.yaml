# drqn-oracle-lean.yaml with the large-margin loss weighted 4 for the whole run (not 1 fading to
# 0.5): the greedy action follows the oracle's labels first and the n-step TD loss second. The
# student of drqn-oracle.yaml matched the labels of its own replay on only 70 % of its updates'
# samples, and the oracle's action on 42 % of the steps of its evaluations (docs/training.md).
inherit: drqn-oracle-lean.yaml
agent:
  margin_weight: 4.0
  margin_weight_final: 4.0
  margin_decay_updates: 0
