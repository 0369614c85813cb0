# Held-out layout (hand-written, never used in training): an L-shaped corridor made of
# interior walls (start-goal 7.2 m, longer than any training episode), with a desk standing in the bend and a floating cabinet (overhang at
# 0.5-1.0 m) along the second leg.
format: drqn-scenario/1
name: "heldout-corridor"
family: custom
arena: {size: [7, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: -2.5, y: -2.6, yaw_deg: 0}
goal: {x: 2.6, y: 2.5}
obstacles:
  - {type: box, center: [-0.75, -0.9], size: [5.5, 0.15], height: 1.0}
  - {type: box, center: [1.0, 1.9], size: [0.15, 3.2], height: 1.0}
  - {type: desk, center: [2.4, -2.3], size: [1.2, 0.6], height: 0.75, yaw_deg: 90}
  - {type: box, center: [3.2, 1.0], size: [0.5, 1.2], height: 0.5, z: 0.5}
  - {type: round_chair, center: [0.2, -2.2], radius: 0.2, height: 0.45}
