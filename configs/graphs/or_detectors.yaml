# The OR scene tracked end to end with the real people detectors: each of the four
# corner Kinect v2 clouds (512x424, xyz only: the detectors run without the HOG stage) into its
# detector.ground_based, the detections into tracker.people, recorded with the truth for pteval:
#
#   ptgraph run configs/graphs/or_detectors.yaml --local --clock sim --speed 0.5 --duration 32
#   pteval tracks report/or_detectors.mcap
#   pteval detections report/or_detectors.mcap
graph: or_detectors
dds: { domain: 47 }
hosts: [master]
frames:
  calibration: ../calibration/or.yaml   # `ptsim calibration configs/scenarios/or.yaml`

replicate:
  - count: 4
    components:
      kinect{i}:
        type: sim.rgbd
        host: master
        params: { scenario: configs/scenarios/or.yaml, camera: "kinect{i}", cloud_colour: false }
        outputs: { cloud: "kinect{i}/points" }
      detector{i}:
        type: detector.ground_based
        host: master
        params:
          camera: "kinect{i}"   # the scenario's name, for pteval detections --scenario
          # The mobile robot's cube is 1.25 m high: people here are taller than 1.3 m.
          min_height_m: 1.3
          # The robot arm bolted to the OR table (configs/scenarios/or.yaml arm), with 10 cm
          # around it: its links rise to 1.6 m, as tall as a person.
          exclude: "3.65 2.9 0.85 4.55 3.7 1.75"
        inputs: { cloud: "kinect{i}/points" }
        outputs: { detections: detections }

components:
  truth:
    type: sim.truth
    host: master
    params: { scenario: configs/scenarios/or.yaml, rate_hz: 30 }
    outputs: { truth: truth }
  tracker:
    type: tracker.people
    host: master
    params: { rate_hz: 30, reorder_window_s: 0.3 }
    inputs: { detections: detections }
    outputs: { tracks: tracks }
  record:
    type: sink.record
    host: master
    params: { file: report/or_detectors.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      detections: { topic: detections, depth: 2000 }
      tracks: { topic: tracks, depth: 2000 }
