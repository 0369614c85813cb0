# drqn scenario; schema: docs/scenario-format.md (units: m, degrees)
format: drqn-scenario/1
name: "office-1"
family: office
seed: 1
level: 0
arena: {size: [8, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: 0.668, y: -2.439, yaw_deg: 53}
goal: {x: 2.715, y: 2.049}
obstacles:
  - {type: desk, center: [-3.169, 0.2], size: [1.462, 0.783], height: 0.728}
  - {type: desk, center: [-1.547, 0.2], size: [1.462, 0.783], height: 0.73}
  - {type: desk, center: [0.603, 0.2], size: [1.168, 0.783], height: 0.756}
  - {type: desk, center: [1.959, 0.2], size: [1.168, 0.783], height: 0.75}
  - {type: desk, center: [3.316, 0.2], size: [1.168, 0.783], height: 0.727}
  - {type: desk, center: [-0.598, -3.118], size: [1.412, 0.665], height: 0.755}
  - {type: shelf, center: [3.793, -1.646], size: [1.035, 0.374], height: 0.922, yaw_deg: 90}
  - {type: round_chair, center: [-1.749, -0.971], radius: 0.238, height: 0.464}
  - {type: round_chair, center: [2.224, -1.063], radius: 0.239, height: 0.435}
  - {type: desk, center: [3.01, 3.109], size: [1.35, 0.682], height: 0.741}
  - {type: desk, center: [-1.207, 3.123], size: [1.525, 0.655], height: 0.746}
  - {type: shelf, center: [-3.771, 2.366], size: [1.145, 0.419], height: 0.9, yaw_deg: -90}
  - {type: round_chair, center: [-0.702, 1.259], radius: 0.21, height: 0.45}
  - {type: round_chair, center: [3.536, 1.583], radius: 0.204, height: 0.452}
