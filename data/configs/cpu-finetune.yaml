
inherit: cpu.yaml
agent:
  epsilon_start: 0.1
train:
  updates_per_step: 0.1
  eval_every: 20000
  checkpoint_every: 20000
  max_wall_s: 4200
  office_share: 0.3
  coffee_share: 0.3
  eval_families: [random, office, coffee]
  init_model: ../models/drqn-base.bin
curriculum:
  start_level: 4
