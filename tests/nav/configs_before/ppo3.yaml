# 3-frame PPO, the paper's "improved version" of Long et al. 2018: 3 consecutive costmaps as
# input channels through 2D convolutions (instead of 1D convolutions over laser scans), a
# categorical policy over the 28 actions and a value head on the same trunk. Trained without
# curriculum, as the paper reports it ("curriculum learning is not applied in the original
# version ... the extended version [with curriculum] does not perform better").
# Differences from cpu.yaml (docs/training.md "Baselines"):
#   algorithm ppo, network ppo3 (dqn3's trunk, half-width like cpu.yaml, FC 256-256; policy and
#   value heads instead of the dueling Q head); the ppo section instead of the DQN agent
#   (standard PPO settings: Adam 3e-4, clip 0.2, GAE lambda 0.95, 4 epochs of minibatch 256 over
#   rollouts of 256 steps x 8 environments, entropy 0.01, value 0.5, gradient-norm clip 0.5;
#   discount 0.97 as every method); no train.updates_per_step / learning_starts (PPO updates
#   after every rollout); curriculum off, final level 4 from the start.
# Same environment, reward scale, 800k-step budget, evaluations and wall-time cap as cpu.yaml.
seed: 0
algorithm: ppo
network: ppo3
architecture:
  convs: [[16, 8, 4], [32, 4, 2], [32, 3, 1]]
  fc: [256, 256]
ppo:
  optimizer: adam
  learning_rate: 3.0e-4
  gamma: 0.97
  gae_lambda: 0.95
  clip: 0.2
  value_coef: 0.5
  entropy_coef: 0.01
  rollout_steps: 256
  epochs: 4
  minibatch: 256
  grad_clip: 0.5
  normalize_advantages: true
train:
  total_env_steps: 800000
  num_envs: 8
  threads: 2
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
