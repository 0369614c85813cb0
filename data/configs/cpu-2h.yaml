
inherit: cpu.yaml
seed: 7
agent:
  epsilon_end: 0.05
train:
  total_env_steps: 2000000
  updates_per_step: 0.15
  max_wall_s: 6600
  office_share: 0.45
  coffee_share: 0.3
  mix_after_curriculum: true
  eval_families: [random, office, coffee]
waypoints:
  enabled: true
tracker:
  enabled: true
