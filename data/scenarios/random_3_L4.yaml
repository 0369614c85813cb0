# drqn scenario; schema: docs/scenario-format.md (units: m, degrees)
format: drqn-scenario/1
name: "random-3-L4"
family: random
seed: 3
level: 4
arena: {size: [8, 8], wall_height: 1, wall_thickness: 0.1}
start: {x: 0.449, y: 0.205, yaw_deg: 115.5}
goal: {x: 1.775, y: 3.027}
obstacles:
  - {type: box, center: [0.818, 1.571], size: [0.613, 0.348], height: 0.861, yaw_deg: 128.1}
  - {type: cylinder, center: [1.026, 2.196], radius: 0.108, height: 0.688}
  - {type: cylinder, center: [1.75, 1.957], radius: 0.265, height: 1.487}
  - {type: box, center: [-3.557, -2.893], size: [0.445, 0.435], height: 0.674, yaw_deg: -164.2}
  - {type: round_table, center: [2.49, -2.232], radius: 0.424, height: 0.706}
  - {type: step, center: [-0.076, -3.005], size: [0.9, 0.478], height: 0.094, yaw_deg: -10.5}
  - {type: cylinder, center: [3.031, 3.572], radius: 0.273, height: 0.835}
  - {type: step, center: [-1.297, -3.404], size: [0.658, 0.497], height: 0.097, yaw_deg: 14.2}
  - {type: cylinder, center: [-0.2, -1.473], radius: 0.148, height: 1.479}
  - {type: box, center: [2.035, 0.741], size: [0.411, 0.384], height: 0.511, yaw_deg: -93.8}
  - {type: cylinder, center: [-2.618, 2.846], radius: 0.246, height: 0.925}
  - {type: shelf, center: [-1.141, -1.568], size: [1.199, 0.396], height: 1.187, yaw_deg: 176.1}
