
inherit: cpu-finetune2.yaml
seed: 5
train:
  updates_per_step: 0.4
  max_wall_s: 4500
  init_model: ../models/drqn.bin
