
inherit: base-dqn.yaml
network: dqn3
