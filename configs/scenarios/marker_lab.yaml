# Marker fusion: three FullHD marker cameras in three corners of a 7 x 6 m lab see the
# robot's AprilTag cube while the robot drives a loop through the middle of the room, stopping
# at each corner to turn on the spot at 0.5 rad/s. Its own Kinect v1 (`robot_camera`, mounted
# on the base's front) sees the two people at times. `ptsim calibration` gives the marker
# cameras in the world and robot_camera on robot_base (the base is placed by marker fusion).
name: marker_lab
seed: 21
duration_s: 40

room:
  size: [7.0, 6.0, 3.0]

cameras:
  # The corners at (0, 0), (7, 0) and (7, 6); each looks at the room centre at the cube's height.
  marker_cam1: { model: rgb_fullhd, position: [0.3, 0.3, 2.0], look_at: [3.5, 3.0, 1.1], seed: 1 }
  marker_cam2: { model: rgb_fullhd, position: [6.7, 0.3, 1.7], look_at: [3.5, 3.0, 1.1], seed: 2 }
  marker_cam3: { model: rgb_fullhd, position: [6.7, 5.7, 2.2], look_at: [3.5, 3.0, 1.1], seed: 3 }
  # On the robot: in the base frame (x forward, y left, z up, origin on the floor under the base
  # centre), on a bar in front of the mast at 1.05 m (seed 004: the Kinect One bar), looking
  # straight ahead: a person of 1.8 m is whole from 2 m on.
  robot_camera:
    model: kinect1
    mount: robot
    position: [0.30, 0.0, 1.05]
    look_at: [3.30, 0.0, 1.05]
    seed: 4

people:
  # Ahead of the robot on the loop's first leg and while it turns at the first corner; out of
  # the marker cameras' lines of sight to the cube.
  - { id: 1, height_m: 1.74, path: { kind: stand, at: [6.3, 2.4] } }
  # Walks slowly to and fro beyond the loop's far side, seen on the third leg.
  - id: 2
    height_m: 1.66
    shirt: [170, 60, 60]
    path: { kind: waypoints, points: [[1.0, 5.0], [4.6, 5.2]], speed_mps: 0.5, pause_s: 2, loop: true }

robot:
  # A loop through the middle of the three cameras: the cube is 2.4 to 5.8 m from them, and at
  # most 4.7 m from the second nearest. A lap: 7.1 m at 0.4 m/s and 2 pi rad of turns, 30.2 s.
  path:
    kind: waypoints
    points: [[3.1, 2.0], [4.9, 1.7], [5.2, 3.2], [4.0, 3.8], [3.0, 3.2]]
    speed_mps: 0.4
    loop: true
    turn_rate_deg_s: 28.65   # 0.5 rad/s
  marker: { cube_size_m: 0.30, tag_size_m: 0.24, centre_height_m: 1.10, tag_ids: [0, 1, 2, 3, 4] }
  odometry: { rate_hz: 50 }
