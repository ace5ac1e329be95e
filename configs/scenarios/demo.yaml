# The demo's rig (configs/demo.yaml): an 8 x 6 m lab with an OR table and a door, two Kinect v1
# on client hosts, a FullHD marker camera, a top-view ToF camera, three people and the robot.
# Every key is described in configs/scenarios/README.md; `ptsim preview` draws it.
name: demo
seed: 7
duration_s: 60

room:
  size: [8.0, 6.0, 3.0]
  boxes:
    - { name: or_table, centre: [4.6, 3.4, 0.45], size: [2.0, 0.8, 0.9], yaw_deg: 10,
        material: { colour: [90, 140, 120], reflectivity: 0.5 } }
    # A door frame in the wall at y = 0: two posts and a lintel.
    - { name: door_post_left, centre: [1.45, 0.1, 1.05], size: [0.1, 0.2, 2.1] }
    - { name: door_post_right, centre: [2.55, 0.1, 1.05], size: [0.1, 0.2, 2.1] }
    - { name: door_lintel, centre: [2.0, 0.1, 2.15], size: [1.2, 0.2, 0.1] }

cameras:
  kinect_a:
    model: kinect1
    position: [0.3, 0.3, 2.6]
    look_at: [4.0, 3.0, 0.9]
    fps: 15        # half the device's rate: the demo runs every host on one 2-core machine
    seed: 1
  kinect_b:
    model: kinect1
    position: [7.7, 5.7, 2.6]
    look_at: [4.0, 3.0, 0.9]
    fps: 15
    seed: 2
  marker_cam:
    model: rgb_fullhd
    position: [7.7, 0.3, 2.4]
    look_at: [4.0, 3.0, 1.0]
    fps: 10        # the tag detector's rate; a FullHD frame costs about 30 ms to render here
    seed: 3
  tof_top:
    model: tof_p100
    position: [4.0, 3.0, 2.95]
    look_at: [4.0, 3.0, 0.0]
    fps: 40
    seed: 4

people:
  - id: 1
    height_m: 1.80
    shirt: [180, 40, 40]
    path: { kind: waypoints, points: [[1.0, 1.1], [6.8, 1.1], [6.8, 4.9], [1.0, 4.9]],
            speed_mps: 1.1, pause_s: [0, 2, 0, 1], loop: true }
  - id: 2
    height_m: 1.62
    shirt: [40, 150, 60]
    beside: 1
    offset_m: 0.6
  - id: 3
    height_m: 1.74
    shirt: [230, 200, 40]
    reflectivity: 0.7
    path: { kind: doorway, from: [2.0, 0.4], to: [2.6, 2.6], speed_mps: 0.9, every_s: 9 }

robot:
  path: { kind: waypoints, points: [[5.5, 2.5], [3.0, 2.5]], speed_mps: 0.35, pause_s: 3, loop: true }
  marker: { cube_size_m: 0.30, tag_size_m: 0.24, centre_height_m: 1.10, tag_ids: [0, 1, 2, 3, 4] }
  odometry: { rate_hz: 50, drift_per_m: 0.02, yaw_drift_deg_per_m: 0.5 }
