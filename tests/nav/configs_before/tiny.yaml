# A small network and a short run on the easiest curriculum level: seconds, for tests and
# for trying the tools. Not a configuration to train a real model with.
seed: 1
network: drqn
architecture:
  convs: [[8, 8, 4], [16, 4, 2], [16, 3, 1]]
  lstm_hidden: 64
  fc: [64]
agent:
  learning_rate: 1.0e-3
  gamma: 0.97
  batch_size: 32
  replay_capacity: 20000
  target_period: 100
  epsilon_start: 1.0
  epsilon_end: 0.1
  epsilon_decay_steps: 3000
  loss: huber
  grad_clip: 10
train:
  total_env_steps: 6000
  num_envs: 4
  threads: 2
  updates_per_step: 0.25
  learning_starts: 500
  eval_every: 3000
  eval_episodes: 30
  eval_level: 0
  eval_seed: 1000000
  checkpoint_every: 0
  reward_scale: 0.01
curriculum:
  enabled: false
env:
  scenario:
    family: random
    level: 0
