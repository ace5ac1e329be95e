# Marker fusion while the robot turns on the spot: the robot spins at 0.5 rad/s in
# the middle of a 7 x 6 m lab for the whole run, its Kinect v1 (`robot_camera`, on the base's
# front) sweeping past two people standing 2 m and 3 m away; three FullHD marker cameras in the
# corners see the cube's faces go round. What "tracks drag while the robot turns" (seed 004) is
# about: a detection must be placed with the camera pose of its own stamp.
name: marker_spin
seed: 22
duration_s: 30

room:
  size: [7.0, 6.0, 3.0]

cameras:
  marker_cam1: { model: rgb_fullhd, position: [0.3, 0.3, 2.0], look_at: [3.5, 3.0, 1.1], seed: 1 }
  marker_cam2: { model: rgb_fullhd, position: [6.7, 0.3, 1.7], look_at: [3.5, 3.0, 1.1], seed: 2 }
  marker_cam3: { model: rgb_fullhd, position: [6.7, 5.7, 2.2], look_at: [3.5, 3.0, 1.1], seed: 3 }
  robot_camera:
    model: kinect1
    mount: robot
    position: [0.30, 0.0, 1.05]
    look_at: [3.30, 0.0, 1.05]
    seed: 4

people:
  - { id: 1, height_m: 1.78, path: { kind: stand, at: [5.5, 3.0] } }     # 2 m along +x
  - { id: 2, height_m: 1.64, shirt: [170, 60, 60],
      path: { kind: stand, at: [1.38, 5.12] } }                            # 3 m at 135 deg

robot:
  # One turn every 12.6 s, counter-clockwise seen from above, starting along +x.
  path: { kind: spin, at: [3.5, 3.0], heading_deg: 0, turn_rate_deg_s: 28.65 }
  marker: { cube_size_m: 0.30, tag_size_m: 0.24, centre_height_m: 1.10, tag_ids: [0, 1, 2, 3, 4] }
  odometry: { rate_hz: 50 }
