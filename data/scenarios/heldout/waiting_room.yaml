# Held-out layout (hand-written, never used in training): a waiting room with two facing rows
# of nine round chairs (seats 0.45 m on thin feet) around a low table (0.42 m), a planter
# whose foliage (0.5-1.3 m) overhangs its pot at one end of the rows and a side table at the
# other, leaving one 0.75 m passage by the west wall; a wall TV at 1.2 m and a water cooler.
format: drqn-scenario/1
name: "heldout-waiting_room"
family: custom
arena: {size: [8, 6.5], wall_height: 1, wall_thickness: 0.1}
start: {x: -2.8, y: -2.4, yaw_deg: 40}
goal: {x: 3.0, y: 2.4}
obstacles:
  - {type: round_chair, center: [-2.08, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-1.56, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-1.04, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-0.52, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [0.0, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [0.52, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [1.04, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [1.56, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [2.08, -0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-2.08, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-1.56, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-1.04, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [-0.52, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [0.0, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [0.52, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [1.04, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [1.56, 0.9], radius: 0.22, height: 0.45}
  - {type: round_chair, center: [2.08, 0.9], radius: 0.22, height: 0.45}
  - {type: desk, center: [0.0, 0.0], size: [1.2, 0.5], height: 0.42}
  - {type: cylinder, center: [3.2, 0.0], radius: 0.3, height: 0.5}
  - {type: cylinder, center: [3.2, 0.0], radius: 0.5, height: 0.8, z: 0.5}
  - {type: round_table, center: [-2.95, 0.0], radius: 0.3, height: 0.55}
  - {type: box, center: [0.0, 3.19], size: [1.2, 0.12], height: 0.7, z: 1.2}
  - {type: cylinder, center: [3.7, 1.2], radius: 0.16, height: 1.1}
