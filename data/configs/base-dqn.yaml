# base.yaml with the DQN agent of cpu.yaml (docs/training.md): batch 64, learning rate 5e-4,
# 3-step returns, target copy every 250 updates, ε decayed over 60k steps, 0.2 updates per step.
inherit: base.yaml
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
  updates_per_step: 0.2
  learning_starts: 5000
