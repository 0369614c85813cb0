# Held-out layout (hand-written, never used in training): three rooms in a row joined by two
# 0.9 m doorways in 2 m interior walls, one near the north wall and one near the south wall
# (a zig-zag route), each with its door leaf standing open; a round table in the first room,
# a desk and chair and a wall cabinet (1.1-1.7 m) beside the second doorway in the middle
# room, a sofa, a low table and a floating TV unit in the last.
format: drqn-scenario/1
name: "heldout-doorways"
family: custom
arena: {size: [9, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: -3.5, y: -1.0, yaw_deg: 35}
goal: {x: 3.4, y: 1.2}
obstacles:
  - {type: box, center: [-1.5, -1.0], size: [0.12, 5.0], height: 2.0}
  - {type: box, center: [-1.5, 2.95], size: [0.12, 1.1], height: 2.0}
  - {type: box, center: [-1.015, 2.38], size: [0.85, 0.04], height: 2.0}
  - {type: box, center: [1.5, -2.9], size: [0.12, 1.2], height: 2.0}
  - {type: box, center: [1.5, 1.05], size: [0.12, 4.9], height: 2.0}
  - {type: box, center: [1.985, -2.32], size: [0.85, 0.04], height: 2.0}
  - {type: shelf, center: [-3.0, -3.3], size: [1.6, 0.4], height: 1.1}
  - {type: round_table, center: [-2.8, 0.9], radius: 0.45, height: 0.74}
  - {type: desk, center: [0.0, 0.0], size: [1.2, 0.6], height: 0.75}
  - {type: round_chair, center: [0.0, 0.5], radius: 0.22, height: 0.46}
  - {type: box, center: [1.265, -0.8], size: [0.35, 1.0], height: 0.6, z: 1.1}
  - {type: box, center: [4.05, -1.5], size: [0.9, 2.0], height: 0.45}
  - {type: desk, center: [2.9, 0.0], size: [0.9, 0.5], height: 0.42}
  - {type: box, center: [1.76, 1.6], size: [0.4, 1.2], height: 0.5, z: 1.0}
