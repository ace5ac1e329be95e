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
# The people detectors find people in their Kinect's cloud and send them in the world frame,
# placed with the camera poses of calibration/demo.yaml (`ptsim calibration
# configs/scenarios/demo.yaml -o configs/calibration/demo.yaml` writes it: run it again after
# moving a camera in the scenario).
#
# Only detections, tag detections, human clouds, tracks and poses cross the LAN; images, depth,
# clouds and ToF frames stay on the client that makes them. `bash tools/demo` runs every host
# on this machine; components not built yet are left out and named (--runnable-only).
graph: demo
dds: { domain: 44 }
hosts: [master, client1, client2]
lan:
  budget_mbps: 100
frames:
  calibration: calibration/demo.yaml   # relative to this file

components:
  # --- client1 ---------------------------------------------------------------------------
  kinect_a:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_a }
    outputs: { cloud: kinect_a/points }
  people_a:
    type: detector.ground_based
    host: client1
    # The robot carries its marker cube 1.10 m high (its top 1.25 m): people here are taller than
    # 1.3 m.
    params: { min_height_m: 1.3, camera: kinect_a }
    inputs: { cloud: kinect_a/points }
    outputs: { detections: detections }
  marker_cam:
    type: sim.rgb
    host: client1
    params: { scenario: configs/scenarios/demo.yaml, camera: marker_cam }
    outputs: { image: marker_cam/image, camera_info: marker_cam/camera_info }
  tags:
    type: marker.tag_detector
    host: client1
    params: { tag_size_m: 0.24 }
    inputs: { image: marker_cam/image, camera_info: marker_cam/camera_info }
    outputs: { tags: tags }

  # --- client2 ---------------------------------------------------------------------------
  kinect_b:
    type: sim.rgbd
    host: client2
    params: { scenario: configs/scenarios/demo.yaml, camera: kinect_b }
    outputs: { cloud: kinect_b/points }
  people_b:
    type: detector.ground_based
    host: client2
    params: { min_height_m: 1.3, camera: kinect_b }   # as people_a
    inputs: { cloud: kinect_b/points }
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
  # The propagator's masks and sim.tof's truth masks, recorded where they are made (they never
  # cross the LAN) for `pteval masks` in the demo's report; one recorder per topic of a type.
  record_tof:
    type: sink.record
    host: client2
    params: { file: report/demo_tof.mcap, overwrite: true }
    inputs: { human_segmentation: { topic: tof_top/humans, depth: 2000 } }
  record_tof_truth:
    type: sink.record
    host: client2
    params: { file: report/demo_tof_truth.mcap, overwrite: true }
    inputs: { human_segmentation: { topic: tof_top/truth_mask, depth: 2000 } }
  # --- master ----------------------------------------------------------------------------
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/demo.yaml, rate_hz: 30, delay_s: 1.0, max_people: 3 }
    outputs: { truth: truth, human_clouds: humans, odometry: odometry }
  tracker:
    type: tracker.people
    host: master
    # A cloud's detections reach the master some 70-170 ms after its stamp here (rendering,
    # detection and DDS on one 2-core machine for all three hosts): a wider window than the
    # default 0.1 s keeps them.
    params: { reorder_window_s: 0.3 }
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
    # Deep queues: on a loaded machine the recorder must not drop the truth the tracks and
    # detections are scored against.
    inputs: { ground_truth: { topic: truth, depth: 2000 }, detections: { topic: detections, depth: 2000 },
              tracks: { topic: tracks, depth: 2000 }, pose_with_covariance: robot/pose,
              tag_detections: { topic: tags, depth: 2000 }, odometry: odometry }
