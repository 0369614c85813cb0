# Fine-tuning of the shipped model: the DRQN trained with cpu.yaml (drqn-base.bin) continues
# on all three scenario families (docs/training.md, "Fine-tuning on the three families"). As
# cpu.yaml except: the networks start from drqn-base.bin; 30 % of the training episodes come
# from the office-like and 30 % from the coffee-like generator, the rest from the random
# family at its final level; exploration stays at ε = 0.1, where cpu.yaml's run ended; a
# replay ratio of 0.1 (more episodes of the new families per update on a slower machine); the
# held-out evaluations every 20k steps on 50 episodes of each family, pooled.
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
  epsilon_start: 0.1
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
  updates_per_step: 0.1
  learning_starts: 5000
  eval_every: 20000
  eval_episodes: 50
  eval_seed: 1000000
  checkpoint_every: 20000
  reward_scale: 0.01
  max_wall_s: 4200
  office_share: 0.3
  coffee_share: 0.3
  eval_families: [random, office, coffee]
  init_model: ../models/drqn-base.bin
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
