# Held-out layout (hand-written, never used in training): a warehouse with three rows of racks
# (shelves, 1.2-1.3 m, the middle row double-sided with a 1 m cut-through), 1.5-1.7 m aisles,
# an empty pallet (0.15 m, under the laser) across one aisle, a low pallet stack (0.3 m), a
# stack of loaded pallets and a forklift with its forks (0.08 m) on the floor.
format: drqn-scenario/1
name: "heldout-warehouse"
family: custom
arena: {size: [10, 8], wall_height: 1, wall_thickness: 0.1}
start: {x: -2.5, y: -3.1, yaw_deg: 40}
goal: {x: 1.8, y: 2.25}
obstacles:
  - {type: shelf, center: [-1.5, 3.55], size: [3.0, 0.9], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [1.5, 3.55], size: [3.0, 0.9], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [-1.75, 1.175], size: [2.5, 0.45], height: 1.3}
  - {type: shelf, center: [-1.75, 0.725], size: [2.5, 0.45], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [1.75, 1.175], size: [2.5, 0.45], height: 1.3}
  - {type: shelf, center: [1.75, 0.725], size: [2.5, 0.45], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [-1.5, -1.225], size: [3.0, 0.45], height: 1.2}
  - {type: shelf, center: [-1.5, -1.675], size: [3.0, 0.45], height: 1.2, yaw_deg: 180}
  - {type: shelf, center: [1.5, -1.225], size: [3.0, 0.45], height: 1.2}
  - {type: shelf, center: [1.5, -1.675], size: [3.0, 0.45], height: 1.2, yaw_deg: 180}
  - {type: box, center: [-1.8, -0.45], size: [1.2, 0.8], height: 0.15}
  - {type: box, center: [1.0, -2.5], size: [1.2, 0.8], height: 0.3}
  - {type: box, center: [-0.3, -3.4], size: [1.0, 1.2], height: 1.0}
  - {type: box, center: [3.0, -3.3], size: [1.2, 0.9], height: 1.25}
  - {type: box, center: [4.05, -3.3], size: [0.9, 0.6], height: 0.08}
