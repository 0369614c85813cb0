# Table 1 of the paper, exactly: Adam 1e-3, discount 0.97, replay 2e5, minibatch 1024, 60x60
# maps, 200-step episodes, exploration 1 -> 0.1, LSTM unrolled 3 steps (orthogonal
# initialiser), the double dueling DRQN with curriculum learning. The paper is silent on the
# exploration schedule's length, the target update and the replay ratio: these follow the
# authors' code (target copy every 500 updates, 50 updates per 200-step episode = 0.25 per
# step). On this 2-core machine an update takes about 1.5 s: see cpu.yaml for the shipped run.
seed: 0
network: drqn
agent:
  optimizer: adam
  learning_rate: 1.0e-3
  gamma: 0.97
  batch_size: 1024
  replay_capacity: 200000
  target_period: 500
  epsilon_start: 1.0
  epsilon_end: 0.1
  epsilon_decay_steps: 500000
  double_q: true
  loss: mse
  grad_clip: 0
train:
  total_env_steps: 2000000
  num_envs: 8
  threads: 2
  updates_per_step: 0.25
  learning_starts: 20000
  eval_every: 100000
  eval_episodes: 100
  checkpoint_every: 100000
  reward_scale: 1.0
curriculum:
  enabled: true
  start_level: 0
  window: 100
  threshold: 0.8
env:
  max_steps: 200
  scenario:
    family: random
