# One command, two hours: the whole training inside the main job's controller (docs/training.md,
# "One command in two hours"). As cpu.yaml except: every observation is steered by the waypoint
# planner and the passage tracker takes the narrow stretches of its path (its actions are
# learned from); once the curriculum reaches its final level, 45 % of the episodes come from the
# office-like and 30 % from the coffee-like generator (the shares of cpu-finetune2.yaml);
# exploration ends at ε = 0.05 (a random action in a 0.70 m passage is often a collision); a
# replay ratio of 0.15; held-out evaluations every 50k steps on 50 episodes of each family,
# pooled; seed 7; a 6 600 s budget.
seed: 7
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
  epsilon_end: 0.05
  epsilon_decay_steps: 60000
  double_q: true
  loss: huber
  huber_delta: 1.0
  grad_clip: 10
  n_step: 3
train:
  total_env_steps: 2000000
  num_envs: 8
  threads: 2
  updates_per_step: 0.15
  learning_starts: 5000
  eval_every: 50000
  eval_episodes: 50
  eval_seed: 1000000
  checkpoint_every: 50000
  reward_scale: 0.01
  max_wall_s: 6600
  office_share: 0.45
  coffee_share: 0.3
  mix_after_curriculum: true
  eval_families: [random, office, coffee]
waypoints:
  enabled: true
tracker:
  enabled: true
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
