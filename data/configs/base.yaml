# What cpu.yaml and the comparisons of docs/training.md ("Baselines") share: the half-width
# trunk (16/32/32 filters, FC 256-256), the budget, the held-out evaluations, the curriculum
# and the random family. Not trained by itself; the configurations inherit it.
seed: 0
architecture:
  convs: [[16, 8, 4], [32, 4, 2], [32, 3, 1]]
  fc: [256, 256]
train:
  total_env_steps: 800000
  num_envs: 8
  threads: 2
  eval_every: 50000
  eval_episodes: 50
  eval_seed: 1000000
  checkpoint_every: 50000
  reward_scale: 0.01
  max_wall_s: 5400
curriculum:
  enabled: true
  start_level: 0
  window: 100
  threshold: 0.75
env:
  scenario:
    family: random
