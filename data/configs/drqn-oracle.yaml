# The network alone, taught by the oracle (issue "The DRQN drives alone"): cpu.yaml's DRQN and
# sensing, the oracle teacher (a planner on the ground-truth map) labelling every step and driving
# a falling share of the first teacher_steps steps (DAgger), DQfD's large-margin loss on its labels
# beside the n-step double-DQN loss, the three families once the curriculum reaches its last level,
# and held-out evaluations of the student alone over the three families.
inherit: cpu.yaml
seed: 11
agent:
  epsilon_start: 0.3
  epsilon_end: 0.03
  epsilon_decay_steps: 300000
  margin: 0.8
  margin_weight: 1.0
  margin_weight_final: 0.5
  margin_decay_updates: 150000
train:
  total_env_steps: 3000000
  max_wall_s: 5100
  teacher: oracle
  teacher_steps: 300000
  office_share: 0.4
  coffee_share: 0.3
  mix_after_curriculum: true
  eval_families: [random, office, coffee]
