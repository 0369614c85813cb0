# Held-out layout (hand-written, never used in training): a cafeteria with large round tables
# (radius 0.6-0.7 m, six-seat, larger than the coffee family's 0.35-0.45 m) and high bar
# tables (radius 0.3 m, top 1.05 m, above the camera) with bar stools (0.75 m), a serving
# counter with a tray rail at 0.85 m overhanging its front, and a tray-return cabinet.
format: drqn-scenario/1
name: "heldout-cafeteria"
family: custom
arena: {size: [9, 8], wall_height: 1, wall_thickness: 0.1}
start: {x: -0.6, y: -3.15, yaw_deg: 80}
goal: {x: 0.2, y: 1.95}
obstacles:
  - {type: round_table, center: [-2.3, 0.6], radius: 0.7, height: 0.74}
  - {type: round_chair, center: [-1.35, 0.6], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-1.825, 1.423], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-2.775, 1.423], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-3.25, 0.6], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-2.775, -0.223], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-1.825, -0.223], radius: 0.2, height: 0.46}
  - {type: round_table, center: [0.4, -0.7], radius: 0.6, height: 0.74}
  - {type: round_chair, center: [0.4, 0.15], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-0.408, -0.437], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-0.1, -1.388], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [0.9, -1.388], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [1.208, -0.437], radius: 0.2, height: 0.46}
  - {type: round_table, center: [2.9, 1], radius: 0.6, height: 0.74}
  - {type: round_chair, center: [3.501, 1.601], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [2.299, 1.601], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [2.299, 0.399], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [3.501, 0.399], radius: 0.2, height: 0.46}
  - {type: round_table, center: [-2.9, -2.4], radius: 0.3, height: 1.05}
  - {type: round_chair, center: [-2.467, -2.15], radius: 0.17, height: 0.75}
  - {type: round_chair, center: [-3.333, -2.15], radius: 0.17, height: 0.75}
  - {type: round_chair, center: [-2.9, -2.9], radius: 0.17, height: 0.75}
  - {type: round_table, center: [3, -2.3], radius: 0.3, height: 1.05}
  - {type: round_chair, center: [3, -1.8], radius: 0.17, height: 0.75}
  - {type: round_chair, center: [3, -2.8], radius: 0.17, height: 0.75}
  - {type: box, center: [0.0, 3.55], size: [5.0, 0.9], height: 0.9}
  - {type: box, center: [0.0, 2.95], size: [5.0, 0.3], height: 0.04, z: 0.85}
  - {type: box, center: [4.1, -0.5], size: [0.8, 1.2], height: 1.1}
