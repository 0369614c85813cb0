
inherit: base.yaml
algorithm: ppo
network: ppo3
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
curriculum:
  enabled: false
env:
  scenario:
    level: 4
