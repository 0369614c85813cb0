# drqn-oracle.yaml with an oracle that prefers wide ways: a metre of way within oracle.soft of an
# obstacle costs up to 21 metres (not 5), so it passes a gap barely wider than the robot only
# when no wider way is near; alone on the tuning seeds it scores 100 / 98 / 98 %
# (docs/training.md, "The oracle").
inherit: drqn-oracle.yaml
oracle:
  clearance_weight: 20
