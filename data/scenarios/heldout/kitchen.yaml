# Held-out layout (hand-written, never used in training): a kitchen with counters along two
# walls (0.9 m), a fridge, a tall pantry, an island whose worktop overhangs its base by 0.3 m
# on the stool side, three bar stools (seat 0.65 m), an open dishwasher door (a flap at
# 0.15 m) and a bin; the direct line crosses the island top and the stools.
format: drqn-scenario/1
name: "heldout-kitchen"
family: custom
arena: {size: [8, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: 2.8, y: -1.8, yaw_deg: 140}
goal: {x: -1.2, y: 1.9}
obstacles:
  - {type: box, center: [-0.9, -3.2], size: [5.0, 0.6], height: 0.9}
  - {type: box, center: [-3.7, -1.0], size: [0.6, 5.0], height: 0.9}
  - {type: box, center: [-3.65, 2.5], size: [0.7, 0.75], height: 1.8}
  - {type: box, center: [3.7, 2.8], size: [0.6, 1.4], height: 2.0}
  - {type: box, center: [0.0, 0.0], size: [2.0, 0.6], height: 0.87}
  - {type: box, center: [0.0, 0.15], size: [2.2, 0.9], height: 0.04, z: 0.87}
  - {type: round_chair, center: [-0.6, 0.85], radius: 0.18, height: 0.65}
  - {type: round_chair, center: [0.0, 0.88], radius: 0.18, height: 0.65}
  - {type: round_chair, center: [0.6, 0.85], radius: 0.18, height: 0.65}
  - {type: box, center: [-1.0, -2.625], size: [0.6, 0.55], height: 0.04, z: 0.15}
  - {type: cylinder, center: [1.9, -2.65], radius: 0.18, height: 0.65}
