# Held-out layout (hand-written, never used in training): a workshop with a wall workbench and
# an island workbench (tops 0.9 m on legs) whose vise overhangs the end, a drill press (head
# 1.05-1.5 m overhanging a thin column, table at 0.7 m), a table saw whose outfeed table
# (0.82 m) overhangs its base by 0.5 m, a low step (0.08 m plinth), a band saw, a shop vac
# and a wall tool cabinet at 1.1 m over free floor.
format: drqn-scenario/1
name: "heldout-workshop"
family: custom
arena: {size: [8, 7], wall_height: 1, wall_thickness: 0.1}
start: {x: -2.8, y: -1.8, yaw_deg: 20}
goal: {x: 2.8, y: 0.9}
obstacles:
  - {type: desk, center: [-1.5, -3.1], size: [2.4, 0.8], height: 0.9}
  - {type: desk, center: [0.5, 0.2], size: [2.0, 0.9], height: 0.9}
  - {type: box, center: [1.6, 0.45], size: [0.3, 0.2], height: 0.15, z: 0.9}
  - {type: box, center: [-2.5, 1.85], size: [0.5, 0.5], height: 0.05}
  - {type: cylinder, center: [-2.5, 2.0], radius: 0.05, height: 1.6}
  - {type: box, center: [-2.5, 1.75], size: [0.35, 0.6], height: 0.45, z: 1.05}
  - {type: box, center: [-2.5, 1.65], size: [0.35, 0.35], height: 0.03, z: 0.7}
  - {type: box, center: [1.8, 2.3], size: [1.0, 0.7], height: 0.85}
  - {type: box, center: [1.8, 1.7], size: [0.8, 0.5], height: 0.03, z: 0.82}
  - {type: step, center: [3.2, -1.2], size: [1.4, 1.0], height: 0.08}
  - {type: box, center: [3.4, 2.6], size: [0.6, 0.6], height: 1.7}
  - {type: cylinder, center: [-0.6, -1.9], radius: 0.2, height: 0.6}
  - {type: box, center: [-3.8, -0.5], size: [0.4, 1.4], height: 0.6, z: 1.1}
