# A desk (top 0.75 m high) beside a straight path: its long edge faces the robot edge-on. With
# the outlier filter at sigma 1 the costmap keeps little more than the desk's near short edge;
# at sigma 2 part of the long edge stays (docs/costmap.md, "Limits"):
#   drqn-sim rollout --scenario data/scenarios/desk_beside_path.yaml --actions 24 --out DIR
#     --frames --config CONFIG.yaml   (a config with pipeline: {sor_k: 10, sor_std: 1 or 2})
format: drqn-scenario/1
name: "desk beside the path"
family: custom
arena: {size: [8, 5], wall_height: 1, wall_thickness: 0.1}
start: {x: -3, y: 0, yaw_deg: 0}
goal: {x: 3.5, y: 0}
obstacles:
  - {type: desk, center: [1.0, -0.8], size: [1.6, 0.7], height: 0.75}
