# cpu-2h.yaml's network, budget and mix, trained without a controller around the student: the
# hybrid stack (straight-to-goal inside) labels every step and drives a falling share of them
# (DAgger), and DQfD's large-margin loss pulls the network toward its actions
# (docs/training.md, "Learning from a teacher").
inherit: cpu-2h.yaml
agent:
  margin_weight: 1.0
  margin_weight_final: 0.3
  margin_decay_updates: 50000
train:
  teacher: hybrid
  teacher_steps: 250000
waypoints:
  enabled: false
tracker:
  enabled: false
