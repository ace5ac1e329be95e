# The flow counter's accuracy scene (seed 003): about 200 crossings of a double door in
# 520 s under the ceiling camera: two people going back and forth on their own (in the door's
# outer lanes, x = 2.05 and 3.95), a pair walking side by side in the middle (x = 3.0 and 0.45 m
# beside it), and eight U-turns at the door that must not count. People meeting in the door pass
# each other 0.5 m apart: the simulator has no collisions, so the lanes keep them from walking
# through each other.
name: doorway_flow
seed: 12
duration_s: 520

room:
  size: [6.0, 6.0, 2.8]
  boxes:
    # A wall across the room at y = 3 with a 2.4 m double door between x = 1.8 and x = 4.2.
    - { name: wall_left, centre: [0.9, 3.0, 1.4], size: [1.8, 0.15, 2.8] }
    - { name: wall_right, centre: [5.1, 3.0, 1.4], size: [1.8, 0.15, 2.8] }
    - { name: lintel, centre: [3.0, 3.0, 2.45], size: [2.4, 0.15, 0.7] }

cameras:
  ceiling: { model: kinect1, position: [3.0, 3.0, 2.75], look_at: [3.0, 3.0, 0.0], seed: 1 }

people:
  - { id: 1, height_m: 1.82, path: { kind: doorway, from: [3.95, 1.0], to: [3.95, 5.0], speed_mps: 1.2, every_s: 8 } }
  - { id: 2, height_m: 1.60, start_s: 2, path: { kind: doorway, from: [2.05, 5.2], to: [2.05, 0.8], speed_mps: 1.0, every_s: 9 } }
  - { id: 3, height_m: 1.75, start_s: 5, path: { kind: doorway, from: [3.0, 0.9], to: [3.0, 5.1], speed_mps: 1.1, every_s: 12 } }
  - { id: 4, height_m: 1.66, beside: 3, offset_m: 0.45 }
  - { id: 10, height_m: 1.70, start_s: 30, path: { kind: u_turn, from: [3.3, 1.0], to: [3.3, 5.0], turn_at: 0.5, speed_mps: 0.9 } }
  - { id: 11, height_m: 1.78, start_s: 90, path: { kind: u_turn, from: [2.7, 5.0], to: [2.7, 1.0], turn_at: 0.5, speed_mps: 0.9 } }
  - { id: 12, height_m: 1.64, start_s: 150, path: { kind: u_turn, from: [3.3, 1.0], to: [3.3, 5.0], turn_at: 0.5, speed_mps: 1.0 } }
  - { id: 13, height_m: 1.88, start_s: 210, path: { kind: u_turn, from: [2.7, 5.0], to: [2.7, 1.0], turn_at: 0.5, speed_mps: 0.8 } }
  - { id: 14, height_m: 1.70, start_s: 270, path: { kind: u_turn, from: [3.3, 1.0], to: [3.3, 5.0], turn_at: 0.5, speed_mps: 0.9 } }
  - { id: 15, height_m: 1.58, start_s: 330, path: { kind: u_turn, from: [2.7, 5.0], to: [2.7, 1.0], turn_at: 0.5, speed_mps: 1.1 } }
  - { id: 16, height_m: 1.81, start_s: 390, path: { kind: u_turn, from: [3.3, 1.0], to: [3.3, 5.0], turn_at: 0.5, speed_mps: 0.9 } }
  - { id: 17, height_m: 1.69, start_s: 450, path: { kind: u_turn, from: [2.7, 5.0], to: [2.7, 1.0], turn_at: 0.5, speed_mps: 0.9 } }
