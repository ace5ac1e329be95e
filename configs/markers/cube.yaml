# The robot's AprilTag cube (seed 004 section 2.3) as the simulator builds it (components/sim:
# cube_size_m 0.30, tag_size_m 0.24, centre 1.10 m above the floor, ids 0-4 front, left, back,
# right, top). marker.fusion reads it; the tag detectors' tag_size_m must be this tag_size_m.
# Format: components/marker/README.md.
cube_frame: cube
chassis_frame: robot_base
cube_size_m: 0.30
tag_size_m: 0.24
tags:
  - { id: 0, face: front }
  - { id: 1, face: left }
  - { id: 2, face: back }
  - { id: 3, face: right }
  - { id: 4, face: top }
# The chassis frame (on the floor under the cube's centre, x forward, z up) in the cube frame.
chassis: { position: [0, 0, -1.10] }
