# A third fine-tuning stage, trained steered by the waypoint planner (docs/waypoints.md;
# measured, not adopted: docs/training.md, "A third stage with waypoints"). As
# cpu-finetune2.yaml except: the networks start from the shipped drqn.bin; every observation
# carries the bearing of a waypoint on the planner's path (the waypoints section); seed 2;
# a 55-minute budget.
seed: 2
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
  max_wall_s: 3300
  office_share: 0.45
  coffee_share: 0.3
  eval_families: [random, office, coffee]
  init_model: ../models/drqn.bin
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
waypoints:
  enabled: true
