# A doorway between two rooms (seed 003): a top-view depth camera in the ceiling over the door,
# two Kinect v1 watching the approach, people crossing both ways, one stop-and-go, one U-turn.
name: doorway
seed: 11
duration_s: 60

room:
  size: [6.0, 6.0, 2.8]
  boxes:
    # A wall across the room at y = 3 with a 1.2 m door between x = 2.4 and x = 3.6.
    - { name: wall_left, centre: [1.2, 3.0, 1.4], size: [2.4, 0.15, 2.8] }
    - { name: wall_right, centre: [4.8, 3.0, 1.4], size: [2.4, 0.15, 2.8] }
    - { name: lintel, centre: [3.0, 3.0, 2.45], size: [1.2, 0.15, 0.7] }

cameras:
  ceiling:       # the counter's camera, looking straight down through the door
    model: kinect1
    position: [3.0, 3.0, 2.75]
    look_at: [3.0, 3.0, 0.0]
    seed: 1
  kinect1:
    model: kinect1
    position: [0.3, 0.3, 2.5]
    look_at: [3.0, 2.6, 0.9]
    seed: 2
  kinect2:
    model: kinect1
    position: [5.7, 5.7, 2.5]
    look_at: [3.0, 3.4, 0.9]
    seed: 3

people:
  - { id: 1, height_m: 1.82, path: { kind: doorway, from: [3.0, 1.0], to: [3.0, 5.0], speed_mps: 1.2, every_s: 7 } }
  - { id: 2, height_m: 1.60, start_s: 2, path: { kind: doorway, from: [2.8, 5.2], to: [3.2, 0.8], speed_mps: 1.0, every_s: 9 } }
  - { id: 3, height_m: 1.71, path: { kind: u_turn, from: [3.3, 0.8], to: [3.3, 4.5], turn_at: 0.5, speed_mps: 0.9 } }
  - id: 4
    height_m: 1.93
    start_s: 10
    path: { kind: waypoints, points: [[2.7, 0.6], [2.7, 2.2], [2.7, 3.8], [2.7, 5.4]], pause_s: [0, 2.5, 0, 0], speed_mps: 1.1 }
