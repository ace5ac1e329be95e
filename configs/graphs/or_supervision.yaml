# Operating-room supervision (seeds 000, 001, 004): four Kinect v2 around the table, six fast
# ToF cameras over it, one FullHD camera watching the robot's marker cube.
#
# - Each Kinect's host segments the users and sends only their floor positions and small,
#   downsampled user clouds (detector.users).
# - The master fuses the users into one cloud per person, tracks people, localises the robot
#   from the marker cube, and checks the human-robot distance.
# - Each ToF camera has its own embedded host running the ToF propagator, which receives the
#   fused human clouds as its (late) ground truth.
# No image, depth image, point cloud or ToF frame leaves its host.
graph: or_supervision
dds: { domain: 21 }
hosts: [master, client1, client2, client3, client4, tof1, tof2, tof3, tof4, tof5, tof6, marker]
lan:
  budget_mbps: 400   # gigabit OR network, with headroom
frames:
  calibration: ../calibration/or.yaml   # `ptsim calibration configs/scenarios/or.yaml`

replicate:
  - count: 4
    components:
      kinect{i}:
        type: sim.rgbd
        host: client{i}
        params:
          camera: "kinect{i}"
          scenario: configs/scenarios/or.yaml
        outputs:
          depth: kinect{i}/depth
          camera_info: kinect{i}/camera_info
      users{i}:
        type: detector.users
        host: client{i}
        inputs:
          depth: kinect{i}/depth
          camera_info: kinect{i}/camera_info
        outputs:
          detections: detections
          users: users
  - count: 6
    components:
      tof{i}:
        type: sim.tof
        host: tof{i}
        params: { camera: "tof{i}", scenario: configs/scenarios/or.yaml }
        outputs:
          frame: tof{i}/frame
      propagator{i}:
        type: tof.propagator
        host: tof{i}
        params: { max_delay_s: 10 }   # flow: dis (default); tvl1 is seed 000's, ~8-35 ms a frame
        inputs:
          frame: tof{i}/frame
          ground_truth: humans
        outputs:   # read by the robot's safety controller on the same host
          segmentation: { topic: "tof{i}/humans", external: true }

components:
  marker_camera:
    type: sim.rgb
    host: marker
    params: { camera: marker_camera, scenario: configs/scenarios/or.yaml }
    outputs: { image: marker/image, camera_info: marker/camera_info }
  tags:
    type: marker.tag_detector
    host: marker
    params: { tag_size_m: 0.24, decimate: 2 }
    inputs: { image: marker/image, camera_info: marker/camera_info }
    outputs: { tags: tags }
  robot:
    type: marker.fusion
    host: master
    params: { cube: configs/markers/cube.yaml }
    inputs: { tags: tags }
    outputs:
      pose: robot/pose
      transforms: { topic: tf, external: true }
  fusion:
    type: fusion.users
    host: master
    inputs: { users: users }
    outputs: { fused: humans }
  tracker:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    outputs: { tracks: { topic: tracks, external: true } }
  safety:
    type: safety.distance
    host: master
    params: { warn_m: 0.4, stop_m: 0.2 }
    inputs: { humans: humans, robot: robot/pose }
    outputs: { status: { topic: safety, external: true } }   # to the robot controller
