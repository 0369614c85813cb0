
inherit: cpu-finetune2.yaml
seed: 2
train:
  max_wall_s: 3300
  init_model: ../models/drqn.bin
waypoints:
  enabled: true
