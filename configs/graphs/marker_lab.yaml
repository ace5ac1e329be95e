# The robot localised by its AprilTag cube (seed 004) in the simulated lab of
# configs/scenarios/marker_lab.yaml: three FullHD marker cameras on three client hosts, each with
# its tag detector next to it (the images never leave the host); the master fuses the tags of
# every camera into the robot's pose and the frames world -> cube -> robot_base, carried between
# fixes by the wheel odometry. The robot's own Kinect, registered through the cube, detects
# people on the robot; their detections are placed with the camera pose at their own stamp.
#
#   ptgraph run configs/graphs/marker_lab.yaml --local --clock sim --speed 0.3 --duration 40
#   pteval poses report/marker_lab.mcap --estimate robot/cube --scenario configs/scenarios/marker_lab.yaml
#   pteval tracks report/marker_lab.mcap
#
# Rendering three FullHD cameras at 30 fps costs about a second of CPU per scenario second here:
# --speed 0.3 lets a 2-core machine keep up (a slower clock drops no frame).
graph: marker_lab
dds: { domain: 26 }
hosts: [master, client1, client2, client3, robot]
lan:
  budget_mbps: 100
frames:
  calibration: ../calibration/marker_lab.yaml   # `ptsim calibration configs/scenarios/marker_lab.yaml`
  topics: [tf]                                  # the robot's frames, from marker fusion

replicate:
  - count: 3
    components:
      marker_cam{i}:
        type: sim.rgb
        host: "client{i}"
        params: { scenario: configs/scenarios/marker_lab.yaml, camera: "marker_cam{i}" }
        outputs: { image: "marker_cam{i}/image", camera_info: "marker_cam{i}/camera_info" }
      tags{i}:
        type: marker.tag_detector
        host: "client{i}"
        inputs: { image: "marker_cam{i}/image", camera_info: "marker_cam{i}/camera_info" }
        outputs: { tags: tags }

components:
  robot_camera:
    type: sim.rgbd
    host: robot
    params: { scenario: configs/scenarios/marker_lab.yaml, camera: robot_camera, cloud_colour: false }
    outputs: { cloud: robot_camera/points }
  robot_people:
    type: detector.ground_based
    host: robot
    params: { camera: robot_camera }
    inputs: { cloud: robot_camera/points }
    outputs: { detections: detections }
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/marker_lab.yaml }
    outputs: { truth: truth, odometry: odometry }   # the odometry stands for the robot's wheels
  localisation:
    type: marker.fusion
    host: master
    params: { cube: configs/markers/cube.yaml }
    inputs: { tags: tags, odometry: odometry }
    outputs:
      pose: { topic: robot/pose, external: true }
      transforms: { topic: tf, external: true }
  cube_pose:   # the cube's own pose too, for pteval poses --frame cube (the 1 cm / 1 deg goal)
    type: marker.fusion
    host: master
    params: { cube: configs/markers/cube.yaml, pose_frame: cube }
    inputs: { tags: tags }
    outputs: { pose: robot/cube }
  tracker:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    outputs: { tracks: { topic: tracks, external: true } }
  record:
    type: sink.record
    host: master
    params: { file: report/marker_lab.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      pose_with_covariance: { topic: robot/cube, depth: 2000 }
      tag_detections: { topic: tags, depth: 2000 }
      detections: { topic: detections, depth: 2000 }
      tracks: { topic: tracks, depth: 2000 }
