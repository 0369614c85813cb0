# Held-out layout (hand-written, never used in training): a lab with a long bench on legs,
# a wall shelf overhanging the path and two stools; the goal is behind the bench's end.
format: drqn-scenario/1
name: "heldout-lab"
family: custom
arena: {size: [7, 6], wall_height: 1, wall_thickness: 0.1}
start: {x: -1.6, y: -1.4, yaw_deg: 20}
goal: {x: 1.9, y: 1.2}
obstacles:
  - {type: desk, center: [0.2, 0.0], size: [2.6, 0.7], height: 0.9}
  - {type: shelf, center: [-0.8, -2.75], size: [1.6, 0.45], height: 1.1}
  - {type: round_chair, center: [-0.6, -0.75], radius: 0.2, height: 0.6}
  - {type: round_chair, center: [1.0, 0.75], radius: 0.2, height: 0.6}
  - {type: box, center: [2.9, -1.2], size: [0.6, 1.2], height: 1.2}
  - {type: step, center: [-1.9, 1.6], size: [0.8, 0.6], height: 0.08}
