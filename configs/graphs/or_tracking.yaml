# The tracker's accuracy scene: the OR scenario's five staff members seen by its four
# corner Kinects, each camera's detections simulated from the ground truth (10% missed, about
# 5% false, 5 cm noise, a 5 cm calibration error per camera), fused by tracker.people, recorded
# with the truth for pteval:
#
#   ptgraph run configs/graphs/or_tracking.yaml --local --clock sim --speed 4 --duration 32
#   pteval tracks report/or_tracking.mcap
graph: or_tracking
dds: { domain: 46 }
hosts: [master]

replicate:
  - count: 4
    components:
      detector{i}:
        type: sim.detections
        host: master
        params:
          scenario: configs/scenarios/or.yaml
          camera: "kinect{i}"
          seed: "{i}"
          miss_rate: 0.1
          false_positives: 0.42
          noise_m: 0.05
          calibration_error_m: 0.05
        inputs: { truth: truth }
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
    # sim.detections gives true detections a confidence of 0.7..1, false ones 0.2..0.7.
    params: { rate_hz: 30, min_confidence: 0.6 }
    inputs: { detections: detections }
    outputs: { tracks: tracks }
  record:
    type: sink.record
    host: master
    params: { file: report/or_tracking.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      detections: { topic: detections, depth: 2000 }
      tracks: { topic: tracks, depth: 2000 }
