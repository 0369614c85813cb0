# The configuration of the shipped model: the paper's network and reward on a 2-core CPU.
# Differences from paper.yaml, each for a reason (docs/training.md):
#   batch 64 instead of 1024 (a paper-size update costs ~180 GFLOP, about 1.5 s here: many
#   small updates learn more per wall-second), learning rate 5e-4 (smaller batches, noisier
#   gradients), rewards scaled by 0.01 for the Huber loss (the paper's ±500 terms would sit
#   deep in its linear part), target copy every 250 updates, ε decayed over 200k steps,
#   a wall-time budget so that one command trains within the hour-scale budget.
seed: 0
network: drqn
agent:
  optimizer: adam
  learning_rate: 5.0e-4
  gamma: 0.97
  batch_size: 64
  replay_capacity: 200000
  target_period: 250
  epsilon_start: 1.0
  epsilon_end: 0.1
  epsilon_decay_steps: 200000
  double_q: true
  loss: huber
  huber_delta: 1.0
  grad_clip: 10
train:
  total_env_steps: 600000
  num_envs: 8
  threads: 2
  updates_per_step: 0.04
  learning_starts: 5000
  eval_every: 50000
  eval_episodes: 50
  eval_seed: 1000000
  checkpoint_every: 50000
  reward_scale: 0.01
  max_wall_s: 4200
curriculum:
  enabled: true
  start_level: 0
  window: 100
  threshold: 0.8
env:
  scenario:
    family: random
