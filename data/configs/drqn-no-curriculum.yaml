
inherit: base-drqn.yaml
curriculum:
  enabled: false
env:
  scenario:
    level: 4
