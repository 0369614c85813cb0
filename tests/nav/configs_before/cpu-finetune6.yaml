# A sixth stage inside the main job's controller, measured (docs/training.md, "A sixth stage
# with the passage tracker"): the shipped model (drqn.bin) continues on all three families as
# in cpu-finetune2.yaml except: every observation is steered by the waypoint planner and the
# passage tracker takes the narrow stretches of its path (its actions are learned from, the
# DRQN's greedy choice elsewhere); seed 6 (other training layouts); a 2 400 s budget.
seed: 6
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
  max_wall_s: 2400
  office_share: 0.45
  coffee_share: 0.3
  eval_families: [random, office, coffee]
  init_model: ../models/drqn.bin
waypoints:
  enabled: true
tracker:
  enabled: true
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
