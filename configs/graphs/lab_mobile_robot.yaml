# A lab with a mobile robot (seed 004): two fixed Kinects on a client, the robot carrying the
# AprilTag cube and its own camera, the master tracking people and the robot. The robot's
# camera is registered into the camera network through the cube; its detections are
# transformed with the camera pose at their own stamp.
graph: lab_mobile_robot
dds: { domain: 22 }
hosts: [master, client1, robot]
lan:
  budget_mbps: 100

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
    params: { camera: robot_camera, scenario: configs/scenarios/lab.yaml }
    outputs: { cloud: robot/points }
  robot_people:
    type: detector.ground_based
    host: robot
    inputs: { cloud: robot/points }
    outputs: { detections: detections }
  localisation:
    type: marker.fusion
    host: master
    params: { cube: configs/markers/cube.yaml, rate_hz: 30 }
    inputs: { tags: tags }
    outputs:   # the robot's navigation and the runtime's transform service read these
      pose: { topic: robot/pose, external: true }
      transforms: { topic: tf, external: true }
  tracker:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    outputs: { tracks: { topic: tracks, external: true } }
