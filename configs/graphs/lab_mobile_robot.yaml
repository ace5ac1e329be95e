# A lab with a mobile robot (seed 004; configs/scenarios/lab.yaml): two fixed Kinects on a
# client, each with a people detector and a tag detector on its colour image next to it; the
# robot carrying the AprilTag cube and its own Kinect, whose people detector runs on the robot;
# the master fusing the tags and the odometry into the robot's pose and tracking the people of
# all three cameras. The robot's camera is registered into the camera network through the cube:
# marker fusion publishes world -> cube -> robot_base on `tf`, the calibration gives
# robot_base -> robot_camera_optical, and its detections are placed with the base's pose at
# their own stamp.
#   ptgraph run configs/graphs/lab_mobile_robot.yaml --local --clock sim --speed 0.3 --duration 100
#   pteval tracks report/lab_mobile_robot.mcap
#   pteval poses report/lab_mobile_robot.mcap --estimate robot/pose
graph: lab_mobile_robot
dds: { domain: 22 }
hosts: [master, client1, robot]
lan:
  budget_mbps: 100

frames:
  calibration: ../calibration/lab.yaml   # `ptsim calibration configs/scenarios/lab.yaml`
  topics: [tf]                           # the robot's frames, from marker fusion

replicate:
  - count: 2
    components:
      kinect{i}:
        type: sim.rgbd
        host: client1
        params:
          camera: "kinect{i}"
          scenario: configs/scenarios/lab.yaml
        outputs:
          cloud: kinect{i}/points   # with its colour, for the people detector's HOG
          rgb: kinect{i}/rgb         # for the tag detector
          rgb_camera_info: kinect{i}/rgb_camera_info
      people{i}:
        type: detector.ground_based
        host: client1
        # The robot's cube tops out at 1.25 m: people here are taller than 1.3 m. The cabinet
        # (2 m tall, lab.yaml) with 5 cm around it would be a person to a detector without HOG.
        params: { camera: "kinect{i}", min_height_m: 1.3, exclude: "8.05 0.35 0 8.75 1.65 2.05" }
        inputs:
          cloud: kinect{i}/points
        outputs:
          detections: detections
      tags{i}:
        type: marker.tag_detector
        host: client1
        inputs:
          image: kinect{i}/rgb
          camera_info: kinect{i}/rgb_camera_info
        outputs:
          tags: tags

components:
  robot_camera:
    type: sim.rgbd
    host: robot
    params: { camera: robot_camera, scenario: configs/scenarios/lab.yaml, cloud_colour: false }
    outputs: { cloud: robot/points }
  robot_people:
    type: detector.ground_based
    host: robot
    params: { camera: robot_camera, min_height_m: 1.3, exclude: "8.05 0.35 0 8.75 1.65 2.05" }   # as people{i}
    inputs: { cloud: robot/points }
    outputs: { detections: detections }
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/lab.yaml }
    outputs: { truth: truth, odometry: odometry }   # the odometry stands for the robot's wheels
  localisation:
    type: marker.fusion
    host: master
    params: { cube: configs/markers/cube.yaml }
    inputs: { tags: tags, odometry: odometry }
    outputs:   # the robot's navigation and the runtime's transform service read these
      pose: { topic: robot/pose, external: true }
      transforms: { topic: tf, external: true }
  tracker:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    outputs: { tracks: { topic: tracks, external: true } }
  record:
    type: sink.record
    host: master
    params: { file: report/lab_mobile_robot.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      pose_with_covariance: { topic: robot/pose, depth: 2000 }
      tag_detections: { topic: tags, depth: 2000 }
      detections: { topic: detections, depth: 2000 }
      tracks: { topic: tracks, depth: 2000 }
