# Ablation "DRQN - curriculum": the DRQN of cpu.yaml trained on the random family's final level
# (4: 12 obstacles, start-goal 3-4.5 m, the level evaluation uses) from the first step.
# Same as `drqn-train --config cpu.yaml --no-curriculum`.
# Difference from cpu.yaml (docs/training.md "Baselines"):
#   curriculum.enabled false and env.scenario.level 4 (the curriculum's window and threshold
#   are then unused).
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
  enabled: false
  start_level: 0
  window: 100
  threshold: 0.75
env:
  scenario:
    family: random
    level: 4
