# Curricular 3-frame DQN (the paper's prior work, Chen et al. 2020): the last 3 costmaps stacked
# as input channels, no LSTM. Everything else is cpu.yaml (the shipped DRQN): the same
# half-width layers (16/32/32 filters, FC 256-256), agent, budget, curriculum and environment.
# Difference from cpu.yaml (docs/training.md "Baselines"):
#   network dqn3 instead of drqn: 3 frames as channels instead of 1 frame per step through an
#   LSTM of 256 unrolled over 3 steps (what the method is).
seed: 0
network: dqn3
architecture:
  convs: [[16, 8, 4], [32, 4, 2], [32, 3, 1]]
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
