# Held-out layout (hand-written, never used in training): a library with three double-sided
# shelf rows and two wall shelves (tops 1.2-1.3 m, slabs overhanging the back panels into
# 0.9-1.2 m aisles), a book cart in the west cross-aisle, a step stool in an aisle and a
# reading table in the east cross-aisle; start and goal at opposite ends of different aisles.
format: drqn-scenario/1
name: "heldout-library"
family: custom
arena: {size: [9, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: -3.6, y: -0.9, yaw_deg: 20}
goal: {x: 3.6, y: 2.3}
obstacles:
  - {type: shelf, center: [-1.2, -3.325], size: [2.4, 0.35], height: 1.3}
  - {type: shelf, center: [1.2, -3.325], size: [2.4, 0.35], height: 1.3}
  - {type: shelf, center: [-1.2, -1.975], size: [2.4, 0.35], height: 1.2, yaw_deg: 180}
  - {type: shelf, center: [1.2, -1.975], size: [2.4, 0.35], height: 1.2, yaw_deg: 180}
  - {type: shelf, center: [-1.2, -1.625], size: [2.4, 0.35], height: 1.2}
  - {type: shelf, center: [1.2, -1.625], size: [2.4, 0.35], height: 1.2}
  - {type: shelf, center: [-1.2, -0.175], size: [2.4, 0.35], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [1.2, -0.175], size: [2.4, 0.35], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [-1.2, 0.175], size: [2.4, 0.35], height: 1.3}
  - {type: shelf, center: [1.2, 0.175], size: [2.4, 0.35], height: 1.3}
  - {type: shelf, center: [-1.2, 1.425], size: [2.4, 0.35], height: 1.25, yaw_deg: 180}
  - {type: shelf, center: [1.2, 1.425], size: [2.4, 0.35], height: 1.25, yaw_deg: 180}
  - {type: shelf, center: [-1.2, 1.775], size: [2.4, 0.35], height: 1.25}
  - {type: shelf, center: [1.2, 1.775], size: [2.4, 0.35], height: 1.25}
  - {type: shelf, center: [-1.2, 3.325], size: [2.4, 0.35], height: 1.3, yaw_deg: 180}
  - {type: shelf, center: [1.2, 3.325], size: [2.4, 0.35], height: 1.3, yaw_deg: 180}
  - {type: box, center: [-3.2, 1.0], size: [0.9, 0.45], height: 1.0}
  - {type: cylinder, center: [-0.8, -1.25], radius: 0.18, height: 0.42}
  - {type: desk, center: [3.5, -1.5], size: [1.2, 0.7], height: 0.75, yaw_deg: 90}
  - {type: round_chair, center: [4.1, -1.5], radius: 0.2, height: 0.45}
