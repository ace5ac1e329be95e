# A lab with a mobile robot (seed 004): two fixed Kinect v1 in opposite corners, people walking
# about, the robot carrying the AprilTag cube and its own Kinect v1 (`robot_camera`, mounted on
# the base's front). `ptsim calibration` gives the fixed Kinects in the world and robot_camera on
# robot_base; configs/graphs/lab_mobile_robot.yaml places the base by marker fusion.
name: lab
seed: 5
duration_s: 60

room:
  size: [9.0, 7.0, 3.0]
  boxes:
    - { name: bench, centre: [1.0, 5.5, 0.45], size: [1.6, 0.7, 0.9], material: { colour: [150, 110, 70] } }
    - { name: cabinet, centre: [8.4, 1.0, 1.0], size: [0.6, 1.2, 2.0] }

cameras:
  kinect1: { model: kinect1, position: [0.3, 0.3, 2.7], look_at: [4.5, 3.5, 0.9], seed: 1 }
  kinect2: { model: kinect1, position: [8.7, 6.7, 2.7], look_at: [4.5, 3.5, 0.9], seed: 2 }
  # In the base frame (x forward, y left, z up, origin on the floor under the base centre), at
  # 1.05 m on the bar in front of the mast (seed 004), looking straight ahead.
  robot_camera: { model: kinect1, mount: robot, position: [0.30, 0.0, 1.05], look_at: [3.30, 0.0, 1.05], seed: 9 }

people:
  - { id: 1, height_m: 1.78, path: { kind: waypoints, points: [[1.5, 1.5], [7.5, 1.5], [7.5, 5.5], [1.5, 5.5]], loop: true, speed_mps: 1.0 } }
  - { id: 2, height_m: 1.66, path: { kind: random_walk, region: [2.5, 2.0, 7.0, 5.5], speed_mps: 0.8 } }
  - { id: 3, height_m: 1.85, path: { kind: stand, at: [6.5, 4.5] } }

robot:
  path: { kind: waypoints, points: [[2.5, 3.5], [6.5, 3.5], [6.5, 2.5]], speed_mps: 0.4, loop: true, pause_s: 2 }
  odometry: { rate_hz: 50, drift_per_m: 0.02, yaw_drift_deg_per_m: 0.5 }
