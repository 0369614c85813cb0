
inherit: base-drqn.yaml
env:
  pipeline:
    sor_k: 10
