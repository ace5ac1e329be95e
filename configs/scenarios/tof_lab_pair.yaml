# The ToF propagator's evaluation scene (seed 000 section 4): a Kinect v2 (the delayed
# ground truth) and ToF cameras around a 2 m x 2 m area where two people walk and stop, 0.6 m apart or more.
# tof_0 and pmd_0 sit 31 cm beside the Kinect with the same view (the paper's set A); tof_45 ..
# tof_180 look at the area from 45 to 180 degrees around it (its set B, table 2).
#   pteval tof configs/scenarios/tof_lab_pair.yaml --camera tof_0 --delay 1
name: tof_lab_pair
seed: 7
duration_s: 60

room:
  size: [5.2, 5.2, 3.0]
  floor: { colour: [120, 120, 120], reflectivity: 0.4 }
  boxes:
    - { name: table, centre: [4.4, 4.4, 0.4], size: [1.0, 0.6, 0.8], material: { colour: [90, 90, 110], reflectivity: 0.5 } }

cameras:
  kinect: { model: kinect2, position: [2.5, 0.3, 2.6], look_at: [2.5, 2.6, 0.9], seed: 1 }
  tof_0: { model: tof_p100, fps: 40, position: [2.81, 0.3, 2.6], look_at: [2.81, 2.6, 0.9], seed: 2 }
  pmd_0: { model: pmd_s3, fps: 20, position: [2.19, 0.3, 2.6], look_at: [2.19, 2.6, 0.9], seed: 3 }
  tof_45: { model: tof_p100, fps: 40, position: [4.126, 0.974, 2.6], look_at: [2.5, 2.6, 0.9], seed: 4 }
  tof_90: { model: tof_p100, fps: 40, position: [4.8, 2.6, 2.6], look_at: [2.5, 2.6, 0.9], seed: 5 }
  tof_135: { model: tof_p100, fps: 40, position: [4.126, 4.226, 2.6], look_at: [2.5, 2.6, 0.9], seed: 6 }
  tof_180: { model: tof_p100, fps: 40, position: [2.5, 4.9, 2.6], look_at: [2.5, 2.6, 0.9], seed: 8 }

people:
  - id: 1
    height_m: 1.78
    shirt: [200, 200, 210]
    path: { kind: waypoints, points: [[1.5, 1.8], [2.3, 1.8], [2.3, 3.4], [1.5, 3.4]],
            speed_mps: 0.8, pause_s: [2, 0, 1, 0], loop: true }
  - id: 2
    height_m: 1.64
    shirt: [60, 140, 120]
    path: { kind: waypoints, points: [[3.6, 3.4], [2.9, 3.4], [2.9, 1.8], [3.6, 1.8]],
            speed_mps: 0.7, pause_s: [0, 3, 0, 1], loop: true }
