# The tag detector's benchmark (tools/bench/tag_bench.cpp): one FullHD marker camera at
# the cube's height and the robot driving straight away from it and back, so that the cube's
# centre is 0.5 to 5.1 m from the camera. Nothing else moves.
name: marker_bench
seed: 11
duration_s: 20

room:
  size: [8.0, 6.0, 3.0]

cameras:
  marker_cam:
    model: rgb_fullhd
    position: [0.3, 3.0, 1.3]
    look_at: [6.0, 3.3, 1.1]
    fps: 30
    seed: 3

robot:
  # 0.5 m from the camera at the first point, 5.1 m at the second; back again (a loop).
  path: { kind: waypoints, points: [[0.75, 3.1], [5.4, 3.4]], speed_mps: 0.5, loop: true }
  marker: { cube_size_m: 0.30, tag_size_m: 0.24, centre_height_m: 1.10, tag_ids: [0, 1, 2, 3, 4] }
