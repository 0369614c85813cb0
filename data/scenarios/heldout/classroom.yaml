# Held-out layout (hand-written, never used in training): a classroom with three rows of three
# two-seat desks (1.2 x 0.6 m, top 0.72 m) with round chairs behind them, 0.9 m aisles
# between the columns, a teacher's desk on a 0.1 m podium step, a bookshelf on the west wall
# and a wall cabinet at 1.05 m on the east wall; start at the back corner, goal at the front.
format: drqn-scenario/1
name: "heldout-classroom"
family: custom
arena: {size: [9, 8], wall_height: 1, wall_thickness: 0.1}
start: {x: 3.6, y: -3.1, yaw_deg: 120}
goal: {x: -2.0, y: 2.4}
obstacles:
  - {type: desk, center: [-2.1, 1.0], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [0.0, 1.0], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [2.1, 1.0], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [-2.1, -0.6], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [0.0, -0.6], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [2.1, -0.6], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [-2.1, -2.2], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [0.0, -2.2], size: [1.2, 0.6], height: 0.72}
  - {type: desk, center: [2.1, -2.2], size: [1.2, 0.6], height: 0.72}
  - {type: round_chair, center: [-2.4, 0.45], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-1.8, 0.45], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-0.3, 0.4], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [0.3, 0.45], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [1.8, 0.45], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [2.4, 0.45], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-2.4, -1.15], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-1.8, -1.15], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-0.3, -1.15], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [0.3, -1.2], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [1.8, -1.15], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [2.4, -1.15], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-2.4, -2.75], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-1.8, -2.75], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [-0.3, -2.75], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [0.3, -2.75], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [1.8, -2.8], radius: 0.2, height: 0.45}
  - {type: round_chair, center: [2.4, -2.75], radius: 0.2, height: 0.45}
  - {type: step, center: [1.5, 3.35], size: [2.6, 1.3], height: 0.1}
  - {type: desk, center: [1.5, 3.25], size: [1.4, 0.7], height: 0.76}
  - {type: round_chair, center: [1.5, 3.75], radius: 0.22, height: 0.5}
  - {type: shelf, center: [-4.3, -1.5], size: [2.0, 0.4], height: 1.2, yaw_deg: -90}
  - {type: box, center: [4.3, 0.5], size: [0.4, 1.5], height: 0.7, z: 1.05}
  - {type: cylinder, center: [-4.2, 3.7], radius: 0.18, height: 0.6}
