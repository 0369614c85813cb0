
inherit: base-dqn.yaml
network: dqn1
