# drqn scenario; schema: docs/scenario-format.md (units: m, degrees)
format: drqn-scenario/1
name: "coffee-2"
family: coffee
seed: 2
level: 0
arena: {size: [8, 8], wall_height: 1, wall_thickness: 0.1}
start: {x: 2.526, y: -3.258, yaw_deg: 138.6}
goal: {x: 1.54, y: 3.188}
obstacles:
  - {type: round_table, center: [-2.432, -2.175], radius: 0.417, height: 0.727}
  - {type: round_chair, center: [-3.136, -1.83], radius: 0.224, height: 0.444}
  - {type: round_chair, center: [-1.693, -2.408], radius: 0.197, height: 0.449}
  - {type: round_table, center: [-2.312, 0.13], radius: 0.446, height: 0.758}
  - {type: round_chair, center: [-2.862, -0.291], radius: 0.182, height: 0.477}
  - {type: round_chair, center: [-1.721, -0.345], radius: 0.208, height: 0.473}
  - {type: round_chair, center: [-1.627, 0.57], radius: 0.212, height: 0.431}
  - {type: round_chair, center: [-2.776, 0.76], radius: 0.228, height: 0.473}
  - {type: round_table, center: [2.219, -0.154], radius: 0.447, height: 0.73}
  - {type: round_chair, center: [2.028, 0.596], radius: 0.211, height: 0.459}
  - {type: round_chair, center: [2.283, -0.84], radius: 0.189, height: 0.435}
  - {type: round_table, center: [-2.238, 2.489], radius: 0.404, height: 0.726}
  - {type: round_chair, center: [-2.977, 2.324], radius: 0.201, height: 0.478}
  - {type: round_chair, center: [-1.673, 1.963], radius: 0.189, height: 0.445}
  - {type: round_chair, center: [-2.135, 3.17], radius: 0.209, height: 0.438}
  - {type: round_table, center: [0.298, 2.456], radius: 0.393, height: 0.741}
  - {type: round_chair, center: [-0.04, 3.066], radius: 0.217, height: 0.444}
  - {type: round_chair, center: [0.611, 1.887], radius: 0.201, height: 0.473}
  - {type: round_table, center: [2.392, 2.438], radius: 0.38, height: 0.74}
  - {type: round_chair, center: [3.059, 2.76], radius: 0.209, height: 0.479}
  - {type: round_chair, center: [1.66, 2.452], radius: 0.215, height: 0.462}
  - {type: round_chair, center: [2.557, 1.798], radius: 0.221, height: 0.449}
