# Held-out layout (hand-written, never used in training): a dining room with a 4 m table (two
# 2 m desks, top 0.75 m) and ten round chairs around it (one pulled out), a high chair, a
# sideboard, a china cabinet (shelf, 1.3 m) and a wall shelf at 1.1 m; start and goal on
# opposite sides of the table, so the robot must go round one end.
format: drqn-scenario/1
name: "heldout-dining"
family: custom
arena: {size: [8, 6], wall_height: 1, wall_thickness: 0.1}
start: {x: -2.6, y: -2.1, yaw_deg: 35}
goal: {x: 2.6, y: 2.1}
obstacles:
  - {type: desk, center: [-1.0, 0.0], size: [2.0, 0.95], height: 0.75}
  - {type: desk, center: [1.0, 0.0], size: [2.0, 0.95], height: 0.75}
  - {type: round_chair, center: [-1.5, 0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [-0.5, 0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [0.5, 0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [1.5, 0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [-1.5, -0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [-0.5, -0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [0.5, -1.1], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [1.5, -0.8], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [-2.3, 0.0], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [2.3, 0.0], radius: 0.22, height: 0.46}
  - {type: round_chair, center: [2.2, 0.65], radius: 0.2, height: 0.75}
  - {type: box, center: [0.0, 2.75], size: [1.8, 0.5], height: 0.9}
  - {type: shelf, center: [-3.8, -0.5], size: [1.2, 0.4], height: 1.3, yaw_deg: -90}
  - {type: box, center: [2.5, -2.85], size: [1.2, 0.3], height: 0.3, z: 1.1}
