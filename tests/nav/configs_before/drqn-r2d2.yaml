# DRQN with R2D2-style recurrent replay (Kapturowski et al. 2019), a variant the paper did not
# have: the agent acts with the LSTM state carried through the whole episode, stores that state
# in the replay, and each training window starts from the stored state after a 3-step burn-in
# without gradient (R2D2's 1:1 burn-in to training-sequence ratio, here 3 + 3 frames).
# The paper's scheme (cpu.yaml) starts every 3-step window from a zero state.
# Difference from cpu.yaml (docs/training.md "Baselines"):
#   agent.stored_state true, agent.burn_in 3. Evaluation acts in the same carried-state mode
#   (the model's metadata says stored_state=1).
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
  stored_state: true
  burn_in: 3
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
