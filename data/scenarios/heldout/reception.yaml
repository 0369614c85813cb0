# Held-out layout (hand-written, never used in training): a reception with an L-shaped counter
# (1.0 m) whose ledge overhangs 0.25 m on the visitor side, a staff desk and chair behind it,
# two queue stanchions with a rope at 0.85 m, a planter whose foliage (0.5-1.4 m) overhangs
# its pot on the direct line, a coat stand (coats 0.7-1.7 m on a thin pole), waiting chairs
# and a low table; start at the entrance, goal by the corridor door in the far corner.
format: drqn-scenario/1
name: "heldout-reception"
family: custom
arena: {size: [9, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: -1.8, y: -2.6, yaw_deg: 50}
goal: {x: 2.6, y: 2.6}
obstacles:
  - {type: box, center: [-1.5, 1.2], size: [2.6, 0.5], height: 1.0}
  - {type: box, center: [-1.5, 1.0], size: [2.7, 0.6], height: 0.05, z: 1.0}
  - {type: box, center: [-0.05, 2.05], size: [0.3, 1.2], height: 1.0}
  - {type: desk, center: [-1.5, 2.7], size: [1.6, 0.7], height: 0.74}
  - {type: round_chair, center: [-1.5, 2.05], radius: 0.25, height: 0.5}
  - {type: cylinder, center: [-2.4, 0.0], radius: 0.04, height: 0.95}
  - {type: cylinder, center: [-0.9, 0.0], radius: 0.04, height: 0.95}
  - {type: box, center: [-1.65, 0.0], size: [1.5, 0.02], height: 0.03, z: 0.85}
  - {type: cylinder, center: [0.8, 0.3], radius: 0.3, height: 0.5}
  - {type: cylinder, center: [0.8, 0.3], radius: 0.6, height: 0.9, z: 0.5}
  - {type: cylinder, center: [3.6, 1.0], radius: 0.04, height: 1.75}
  - {type: cylinder, center: [3.6, 1.0], radius: 0.3, height: 1.0, z: 0.7}
  - {type: round_chair, center: [4.0, -1.8], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [4.0, -1.3], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [4.0, -0.8], radius: 0.22, height: 0.45}
  - {type: desk, center: [3.3, -1.3], size: [0.5, 0.9], height: 0.42}
