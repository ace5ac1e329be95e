# The demo: three people and the robot in a simulated lab (configs/scenarios/demo.yaml).
#
#   client1  Kinect v1 "kinect_a" with its people detector; the FullHD marker camera with its
#            AprilTag detector
#   client2  Kinect v1 "kinect_b" with its people detector; the top-view ToF camera with the ToF
#            propagator, which gets the master's (late) human clouds as ground truth
#   master   the ground truth, the tracker, the robot's marker fusion, the tracker's live scores
#            (eval.tracks), and a recorder of what crosses to the master (truth, detections,
#            tracks, the robot pose)
#
# Until the people detectors run (issue 7), sim.detections stands in for each of them next to
# its Kinect: detections of what that camera sees, made from the ground truth.
#
# Only detections, tag detections, human clouds, tracks and poses cross the LAN; images, depth,
# clouds and ToF frames stay on the client that makes them. `bash tools/demo` runs every host
# on this machine; components not built yet are left out and named (--runnable-only).
graph: demo
dds: { domain: 44 }
hosts: [master, client1, client2]
lan:
  budget_mbps: 100

components:
  # --- client1 ---------------------------------------------------------------------------
  kinect_a:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_a }
    outputs: { cloud: kinect_a/points, rgb: kinect_a/rgb }
  people_a:
    type: detector.ground_based
    host: client1
    inputs: { cloud: kinect_a/points, rgb: kinect_a/rgb }
    outputs: { detections: detections }
  marker_cam:
    type: sim.rgb
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: marker_cam }
    outputs: { image: marker_cam/image }
  tags:
    type: marker.tag_detector
    host: client1
    params: { tag_size_m: 0.24 }
    inputs: { image: marker_cam/image }
    outputs: { tags: tags }

  # Until detector.ground_based runs (issue 7): what kinect_a sees, from the ground truth, with
  # detector-like noise, misses and false detections. Remove it then.
  people_a_sim:
    type: sim.detections
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_a, seed: 1, miss_rate: 0.1,
              false_positives: 0.2 }
    inputs: { truth: truth }
    outputs: { detections: detections }

  # --- client2 ---------------------------------------------------------------------------
  kinect_b:
    type: sim.rgbd
    host: client2
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_b }
    outputs: { cloud: kinect_b/points, rgb: kinect_b/rgb }
  people_b:
    type: detector.ground_based
    host: client2
    inputs: { cloud: kinect_b/points, rgb: kinect_b/rgb }
    outputs: { detections: detections }
  people_b_sim:   # kinect_b's stand-in, as people_a_sim
    type: sim.detections
    host: client2
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_b, seed: 2, miss_rate: 0.1,
              false_positives: 0.2 }
    inputs: { truth: truth }
    outputs: { detections: detections }
  tof_top:
    type: sim.tof
    host: client2
    params: { scenario: configs/scenarios/demo.yaml, camera: tof_top }
    outputs: { frame: tof_top/frame, truth_mask: tof_top/truth_mask }
  propagator:
    type: tof.propagator
    host: client2
    inputs: { frame: tof_top/frame, ground_truth: humans }
    outputs:   # read by the robot's safety controller, outside this graph
      segmentation: { topic: tof_top/humans, external: true }
  # --- master ----------------------------------------------------------------------------
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/demo.yaml, rate_hz: 30, delay_s: 1.0, max_people: 3 }
    outputs: { truth: truth, human_clouds: humans, odometry: odometry }
  tracker:
    type: tracker.people
    host: master
    params: { min_confidence: 0.6 }   # sim.detections: false ones have 0.2..0.7
    inputs: { detections: detections }
    outputs: { tracks: tracks }
  scores:   # the tracker against the truth, live (pteval scores the recording too)
    type: eval.tracks
    host: master
    params: { report: report/tracking.txt }
    inputs: { truth: truth, tracks: tracks }
  robot:
    type: marker.fusion
    host: master
    params: { cube: configs/markers/demo_cube.yaml }
    inputs: { tags: tags, odometry: odometry }
    outputs: { pose: robot/pose, transforms: { topic: tf, external: true } }
  record:
    type: sink.record
    host: master
    params: { file: report/demo.mcap, overwrite: true }
    inputs: { ground_truth: truth, detections: detections, tracks: tracks,
              pose_with_covariance: robot/pose, odometry: odometry }
