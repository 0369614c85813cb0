
inherit: cpu-finetune2.yaml
seed: 6
train:
  max_wall_s: 2400
  init_model: ../models/drqn.bin
waypoints:
  enabled: true
tracker:
  enabled: true
