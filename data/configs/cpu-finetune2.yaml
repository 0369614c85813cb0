
inherit: cpu-finetune.yaml
seed: 1
agent:
  learning_rate: 2.0e-4
  epsilon_start: 0.05
  epsilon_end: 0.05
train:
  max_wall_s: 6300
  office_share: 0.45
  init_model: ../models/drqn-ft1.bin
