
inherit: base-drqn.yaml
agent:
  stored_state: true
  burn_in: 3
