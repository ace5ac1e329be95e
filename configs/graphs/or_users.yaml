# The per-user pipeline (seed 001) on one of the OR's corner Kinect v2: its depth into
# detector.users, the user clouds into fusion.users, recorded with the truth for pteval:
#
#   ptgraph run configs/graphs/or_users.yaml --local --clock sim --speed 1 --duration 20
#   pteval detections report/or_users.mcap --scenario configs/scenarios/or.yaml
graph: or_users
dds: { domain: 48 }
hosts: [master]
frames:
  calibration: ../calibration/or.yaml   # `ptsim calibration configs/scenarios/or.yaml`

components:
  kinect1:
    type: sim.rgbd
    host: master
    params: { scenario: configs/scenarios/or.yaml, camera: kinect1, publish_cloud: false }
    outputs: { depth: kinect1/depth, camera_info: kinect1/camera_info }
  users1:
    type: detector.users
    host: master
    params: { camera: kinect1 }   # the scenario's name, for pteval detections --scenario
    inputs: { depth: kinect1/depth, camera_info: kinect1/camera_info }
    outputs: { detections: detections, users: users }
  fusion:
    type: fusion.users
    host: master
    inputs: { users: users }
    outputs: { fused: humans }
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/or.yaml }
    outputs: { truth: truth }
  record:
    type: sink.record
    host: master
    params: { file: report/or_users.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      detections: { topic: detections, depth: 2000 }
      human_clouds: { topic: humans, depth: 200 }
