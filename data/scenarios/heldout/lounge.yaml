# Held-out layout (hand-written, never used in training): a lounge with low sofas (boxes),
# two coffee tables on a central foot, stools and a pillar between start and goal. The start
# keeps 0.8 m from the nearest table edge (the generators keep 0.5 m: the camera is blind
# nearer than 0.8 m).
format: drqn-scenario/1
name: "heldout-lounge"
family: custom
arena: {size: [8, 6], wall_height: 1, wall_thickness: 0.1}
start: {x: -2.7, y: 0.3, yaw_deg: 0}
goal: {x: 2.2, y: -0.2}
obstacles:
  - {type: box, center: [-1.6, 1.9], size: [1.8, 0.8], height: 0.45}
  - {type: box, center: [1.4, -2.0], size: [1.8, 0.8], height: 0.45}
  - {type: round_table, center: [-1.2, 0.1], radius: 0.45, height: 0.55}
  - {type: round_table, center: [1.3, 0.9], radius: 0.4, height: 0.7}
  - {type: cylinder, center: [0.1, -0.6], radius: 0.2, height: 1.0}
  - {type: round_chair, center: [-0.4, 1.2], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [2.2, -0.9], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-2.2, -1.3], radius: 0.2, height: 0.45}
