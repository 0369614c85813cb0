# A round table whose top (radius 0.5 m, 0.75 m high) stands between start and goal; its
# single foot is 1.2 m ahead. Driving straight (action 24) hits the top with the foot out
# of reach: drqn-sim rollout --scenario data/scenarios/table_top_collision.yaml
#   --actions 24,24,24,24,24 --out DIR  ends in a collision (r_collision = -500) at step 4.
format: drqn-scenario/1
name: "table-top collision"
family: custom
arena: {size: [6, 4], wall_height: 1, wall_thickness: 0.1}
start: {x: -1.5, y: 0, yaw_deg: 0}
goal: {x: 1.5, y: 0}
obstacles:
  - {type: round_table, center: [-0.3, 0], radius: 0.5, height: 0.75}
  - {type: round_chair, center: [-0.2, 0.75], radius: 0.22, height: 0.45}
  - {type: step, center: [0.9, -1.2], size: [0.8, 0.5], height: 0.08}
