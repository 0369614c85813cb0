# Held-out layout (hand-written, never used in training): an L-shaped corridor 1.7 m wide
# between 2 m interior walls (start-goal 9 m), with a bench (seat 0.45 m on legs) in each
# leg, a radiator hung at 0.15-0.7 m, a hose cabinet (1.0-1.6 m) and a notice-board case
# (1.1-1.7 m) on the inner wall, a drinking fountain (0.7-1.0 m) and a planter in the bend
# whose foliage overhangs its pot.
format: drqn-scenario/1
name: "heldout-l_corridor_bench"
family: custom
arena: {size: [9, 8], wall_height: 1, wall_thickness: 0.1}
start: {x: -3.3, y: -3.15, yaw_deg: 0}
goal: {x: 3.65, y: 2.6}
obstacles:
  - {type: box, center: [-0.85, -2.225], size: [7.3, 0.15], height: 2.0}
  - {type: box, center: [2.725, 0.85], size: [0.15, 6.3], height: 2.0}
  - {type: desk, center: [0.8, -3.75], size: [1.6, 0.4], height: 0.45}
  - {type: box, center: [-1.2, -2.425], size: [0.6, 0.25], height: 0.6, z: 1.0}
  - {type: box, center: [-2.0, -3.94], size: [1.0, 0.12], height: 0.55, z: 0.15}
  - {type: cylinder, center: [4.1, -3.6], radius: 0.25, height: 0.45}
  - {type: cylinder, center: [4.1, -3.6], radius: 0.4, height: 0.8, z: 0.45}
  - {type: desk, center: [4.275, 0.3], size: [1.5, 0.45], height: 0.45, yaw_deg: 90}
  - {type: box, center: [2.95, 1.1], size: [0.3, 1.0], height: 0.6, z: 1.1}
  - {type: box, center: [2.975, -0.3], size: [0.35, 0.4], height: 0.3, z: 0.7}
  - {type: cylinder, center: [3.0, -1.2], radius: 0.18, height: 0.7}
