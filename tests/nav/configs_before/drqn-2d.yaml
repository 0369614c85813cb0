# 2D-input DRQN (a comparison the paper argued but did not measure): the DRQN of cpu.yaml on a
# costmap that marks only points 0.55-0.65 m above the floor, a thin slice at the camera's
# 0.60 m height: what a 2D laser would give. Table tops, low steps and overhangs vanish unless a
# leg or wall crosses the slice; floor points and raytrace clearing are unchanged.
# Difference from cpu.yaml (docs/training.md "Baselines"):
#   env.costmap.slice_2d true (band 0.55-0.65 m). The model records the slice in its metadata;
#   drqn-eval applies it (or refuses an environment without it).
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
  costmap:
    slice_2d: true
    slice_min_height: 0.55
    slice_max_height: 0.65
  scenario:
    family: random
