# An operating room (seeds 000, 001): four Kinect v2 in the corners, six ToF cameras in the
# ceiling over the table, a FullHD camera on the robot's marker cube, a static robot arm at the
# table, five staff members moving around the patient (the tracker's accuracy scene).
name: or
seed: 3
duration_s: 120

room:
  size: [7.0, 6.0, 3.0]
  floor: { colour: [120, 150, 150], reflectivity: 0.4 }
  boxes:
    - { name: or_table, centre: [3.5, 3.0, 0.45], size: [2.1, 0.7, 0.9], material: { colour: [70, 90, 110], reflectivity: 0.5 } }
    - { name: instrument_table, centre: [5.4, 1.3, 0.45], size: [0.9, 0.6, 0.9] }

cameras:
  kinect1: { model: kinect2, position: [0.3, 0.3, 2.7], look_at: [3.5, 3.0, 0.9], seed: 1 }
  kinect2: { model: kinect2, position: [6.7, 0.3, 2.7], look_at: [3.5, 3.0, 0.9], seed: 2 }
  kinect3: { model: kinect2, position: [6.7, 5.7, 2.7], look_at: [3.5, 3.0, 0.9], seed: 3 }
  kinect4: { model: kinect2, position: [0.3, 5.7, 2.7], look_at: [3.5, 3.0, 0.9], seed: 4 }
  tof1: { model: tof_p100, fps: 40, position: [2.3, 2.2, 2.95], look_at: [2.3, 2.2, 0.0], seed: 11 }
  tof2: { model: tof_p100, fps: 40, position: [3.5, 2.2, 2.95], look_at: [3.5, 2.2, 0.0], seed: 12 }
  tof3: { model: tof_p100, fps: 40, position: [4.7, 2.2, 2.95], look_at: [4.7, 2.2, 0.0], seed: 13 }
  tof4: { model: tof_p100, fps: 40, position: [2.3, 3.8, 2.95], look_at: [2.3, 3.8, 0.0], seed: 14 }
  tof5: { model: tof_p100, fps: 40, position: [3.5, 3.8, 2.95], look_at: [3.5, 3.8, 0.0], seed: 15 }
  tof6: { model: tof_p100, fps: 40, position: [4.7, 3.8, 2.95], look_at: [4.7, 3.8, 0.0], seed: 16 }
  marker_camera: { model: rgb_fullhd, position: [6.7, 3.0, 2.5], look_at: [4.0, 3.0, 1.0], seed: 5 }

people:
  - { id: 1, height_m: 1.80, shirt: [60, 140, 120], path: { kind: waypoints, points: [[2.0, 1.9], [4.8, 1.9]], pause_s: 4, loop: true, speed_mps: 0.6 } }
  - { id: 2, height_m: 1.65, shirt: [60, 140, 120], path: { kind: waypoints, points: [[2.2, 4.1], [4.6, 4.1]], pause_s: 6, loop: true, speed_mps: 0.5 } }
  - { id: 3, height_m: 1.72, shirt: [90, 110, 160], path: { kind: random_walk, region: [0.8, 0.6, 6.2, 1.3], speed_mps: 0.9 } }
  - { id: 4, height_m: 1.68, shirt: [60, 140, 120], path: { kind: random_walk, region: [1.0, 2.4, 1.9, 3.6], speed_mps: 0.4 } }
  - { id: 5, height_m: 1.85, shirt: [90, 110, 160], path: { kind: waypoints, points: [[0.9, 5.3], [6.2, 5.3], [6.5, 2.4], [6.2, 5.3]], pause_s: 3, loop: true, speed_mps: 1.0 } }

robot:
  path: { kind: waypoints, points: [[5.8, 4.6], [5.0, 4.6]], pause_s: 5, loop: true, speed_mps: 0.2 }

arm:
  links:
    - { from: [4.4, 3.55, 0.9], to: [4.4, 3.55, 1.5], radius: 0.07 }
    - { from: [4.4, 3.55, 1.5], to: [4.0, 3.2, 1.6], radius: 0.06 }
    - { from: [4.0, 3.2, 1.6], to: [3.8, 3.05, 1.25], radius: 0.05 }
