# Seed 004's drag, measured: the robot spins on the spot at 0.5 rad/s
# (configs/scenarios/marker_spin.yaml) while its own Kinect sweeps past two people standing 2 and
# 3 m away. Three FullHD marker cameras register the robot through its cube, without odometry
# (the seed's setting). The robot camera's people are detected once and placed twice, side by
# side in one run: with the camera pose at each cloud's own stamp (waiting for the fix of that
# stamp), and with the latest pose known when the cloud is processed (what makes tracks drag).
#
#   ptgraph run configs/graphs/marker_spin.yaml --local --clock sim --speed 0.3 --duration 100
#   pteval tracks report/marker_spin.mcap          # the pose at each stamp
#   pteval tracks report/marker_spin_latest.mcap   # the latest pose
graph: marker_spin
dds: { domain: 27 }
hosts: [master, client1, client2, client3, robot]
lan:
  budget_mbps: 100
frames:
  calibration: ../calibration/marker_spin.yaml   # `ptsim calibration configs/scenarios/marker_spin.yaml`
  topics: [tf]

replicate:
  - count: 3
    components:
      marker_cam{i}:
        type: sim.rgb
        host: "client{i}"
        params: { scenario: configs/scenarios/marker_spin.yaml, camera: "marker_cam{i}" }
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
    params: { scenario: configs/scenarios/marker_spin.yaml, camera: robot_camera, cloud_colour: false }
    outputs: { cloud: robot_camera/points }
  people_at_stamp:
    type: detector.ground_based
    host: robot
    params: { camera: robot_camera, pose_at: stamp, pose_wait_s: 0.8 }
    inputs: { cloud: robot_camera/points }
    outputs: { detections: detections/stamp }
  people_latest:
    type: detector.ground_based
    host: robot
    params: { camera: robot_camera, pose_at: latest }
    inputs: { cloud: robot_camera/points }
    outputs: { detections: detections/latest }
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/marker_spin.yaml }
    outputs: { truth: truth }
  localisation:
    type: marker.fusion
    host: master
    # As slow as seed 004's registration: a fix every 0.5 s, no prediction between fixes (the
    # latest pose is the latest fix, up to half a second old).
    params: { cube: configs/markers/cube.yaml, pose_frame: cube, predict: false, rate_hz: 2 }
    inputs: { tags: tags }
    outputs:
      pose: robot/cube
      transforms: { topic: tf, external: true }
  tracker_stamp:
    type: tracker.people
    host: master
    # Detections placed at their stamp wait for the fix of that stamp: a wider reorder window.
    params: { reorder_window_s: 1.0 }
    inputs: { detections: detections/stamp }
    outputs: { tracks: tracks/stamp }
  tracker_latest:
    type: tracker.people
    host: master
    params: { reorder_window_s: 1.0 }
    inputs: { detections: detections/latest }
    outputs: { tracks: tracks/latest }
  record:   # one recording per placement: pteval tracks reads one tracks topic of a type
    type: sink.record
    host: master
    params: { file: report/marker_spin.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      pose_with_covariance: { topic: robot/cube, depth: 2000 }
      tag_detections: { topic: tags, depth: 2000 }
      detections: { topic: detections/stamp, depth: 2000 }
      tracks: { topic: tracks/stamp, depth: 2000 }
  record_latest:
    type: sink.record
    host: master
    params: { file: report/marker_spin_latest.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      detections: { topic: detections/latest, depth: 2000 }
      tracks: { topic: tracks/latest, depth: 2000 }
