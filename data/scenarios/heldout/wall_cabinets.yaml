# Held-out layout (hand-written, never used in training): a workroom with a big table and
# chairs in the middle and wall cabinets hanging over free floor along both long walls (from
# 1.0-1.2 m up, 0.45-0.7 m deep): a 2D laser at 0.3 m sees 1.6 m wide passages, at the
# robot's height they are 0.95-1.05 m; also a wall boiler and a thin wall shelf at 1.15 m.
format: drqn-scenario/1
name: "heldout-wall_cabinets"
family: custom
arena: {size: [8, 6], wall_height: 1, wall_thickness: 0.1}
start: {x: -3.1, y: 0.0, yaw_deg: 0}
goal: {x: 3.1, y: 0.0}
obstacles:
  - {type: desk, center: [0.0, 0.0], size: [2.8, 1.8], height: 0.75}
  - {type: round_chair, center: [-0.9, 1.15], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [0.3, 1.15], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [-0.3, -1.15], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [0.9, -1.15], radius: 0.2, height: 0.46}
  - {type: round_chair, center: [1.75, 0.0], radius: 0.2, height: 0.46}
  - {type: box, center: [-0.75, 2.7], size: [3.5, 0.6], height: 0.7, z: 1.05}
  - {type: box, center: [2.05, 2.85], size: [1.5, 0.3], height: 0.03, z: 1.15}
  - {type: box, center: [0.8, -2.65], size: [3.6, 0.7], height: 0.6, z: 1.2}
  - {type: box, center: [-2.0, -2.825], size: [0.45, 0.35], height: 0.8, z: 1.0}
  - {type: box, center: [-3.8, 1.75], size: [0.4, 1.5], height: 0.7, z: 1.05}
