# The configuration of the shipped model: the paper's network structure and reward on a
# 2-core CPU. Differences from paper.yaml, each for a reason (docs/training.md):
#   half-width layers (16/32/32 filters, LSTM 256, FC 256-256: an update costs a quarter),
#   batch 64 instead of 1024 (many small updates learn more per wall-second), learning rate
#   5e-4 (smaller batches, noisier gradients), 3-step returns, rewards scaled by 0.01 for the
#   Huber loss (the paper's ±500 terms would sit deep in its linear part), target copy every
#   250 updates, ε decayed over 60k steps (the curriculum judges exploring episodes), a
#   wall-time budget, and the outlier filter's k = 10 for the simulated 80×60 camera (k = 50
#   removes thin table-top edges there and keeps isolated speckles).
seed: 0
network: drqn
architecture:
  convs: [[16, 8, 4], [32, 4, 2], [32, 3, 1]]
  lstm_hidden: 256
  fc: [256, 256]
agent:
  optimizer: adam
  learning_rate: 5.0e-4
  gamma: 0.97
  batch_size: 64
  replay_capacity: 200000
  target_period: 250
  epsilon_start: 1.0
  epsilon_end: 0.1
  epsilon_decay_steps: 60000
  double_q: true
  loss: huber
  huber_delta: 1.0
  grad_clip: 10
  n_step: 3
train:
  total_env_steps: 800000
  num_envs: 8
  threads: 2
  updates_per_step: 0.2
  learning_starts: 5000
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
  pipeline:
    sor_k: 10
