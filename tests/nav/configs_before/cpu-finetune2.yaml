# The second fine-tuning stage, the shipped model: the model of cpu-finetune.yaml
# (drqn-ft1.bin) continues on all three families (docs/training.md, "The second stage"). As
# cpu-finetune.yaml except: the networks start from drqn-ft1.bin; 45 % of the training
# episodes come from the office-like generator (the family it fails most on), 30 % from the
# coffee-like one, 25 % random at the final level; a learning rate of 2e-4 (the first stage's
# held-out evaluations at 5e-4 swung between 46 and 53 % on its plateau); exploration at
# ε = 0.05 (a random action in a 0.70 m passage is often a collision); seed 1 (other
# training layouts than the first stage's).
seed: 1
network: drqn
architecture:
  convs: [[16, 8, 4], [32, 4, 2], [32, 3, 1]]
  lstm_hidden: 256
  fc: [256, 256]
agent:
  optimizer: adam
  learning_rate: 2.0e-4
  gamma: 0.97
  batch_size: 64
  replay_capacity: 200000
  target_period: 250
  epsilon_start: 0.05
  epsilon_end: 0.05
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
  updates_per_step: 0.1
  learning_starts: 5000
  eval_every: 20000
  eval_episodes: 50
  eval_seed: 1000000
  checkpoint_every: 20000
  reward_scale: 0.01
  max_wall_s: 6300
  office_share: 0.45
  coffee_share: 0.3
  eval_families: [random, office, coffee]
  init_model: ../models/drqn-ft1.bin
curriculum:
  enabled: true
  start_level: 4
  window: 100
  threshold: 0.75
env:
  scenario:
    family: random
  pipeline:
    sor_k: 10
