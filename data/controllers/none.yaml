# The network alone (the paper's system): its greedy action every step, nothing between it and
# the wheels. docs/controller.md lists every key.
controller:
  planner: {enabled: false}
  tracker: {enabled: false}
  recovery: {enabled: false}
  scan: {enabled: false}
  shield: {enabled: false}
