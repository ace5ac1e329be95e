# The flow counter's accuracy scene: the doorway_flow scenario's ~200 crossings seen by
# the ceiling camera (its detections simulated from the ground truth: 10% missed, false ones,
# 5 cm noise), tracked by tracker.people, counted by counter.flow, recorded with the truth:
#
#   ptgraph run configs/graphs/doorway_flow.yaml --local --clock sim --speed 8 --duration 66
#   pteval flow report/doorway_flow.mcap --zones configs/zones/doorway.yaml
graph: doorway_flow
dds: { domain: 47 }
hosts: [door]

components:
  truth:
    type: sim.truth
    host: door
    params: { scenario: configs/scenarios/doorway_flow.yaml, rate_hz: 30, max_people: 12 }
    outputs: { truth: truth }
  heads:
    type: sim.detections
    host: door
    params:
      scenario: configs/scenarios/doorway_flow.yaml
      camera: ceiling
      seed: 5
      miss_rate: 0.1
      false_positives: 0.3
      noise_m: 0.05
    inputs: { truth: truth }
    outputs: { detections: detections }
  tracker:
    type: tracker.people
    host: door
    # People leave the small view for good: forget them soon, so that the next person in the
    # door does not inherit a lost track's id.
    params: { rate_hz: 30, lost_after_s: 0.3, delete_after_s: 0.6 }
    inputs: { detections: detections }
    outputs: { tracks: tracks }
  counter:
    type: counter.flow
    host: door
    params: { zones: configs/zones/doorway.yaml, event_log: report/doorway_flow.events }
    inputs: { tracks: tracks }
    outputs: { events: flow_events, count: flow_count }
  record:
    type: sink.record
    host: door
    params: { file: report/doorway_flow.mcap, overwrite: true }
    inputs:
      ground_truth: { topic: truth, depth: 2000 }
      tracks: { topic: tracks, depth: 2000 }
      flow_event: { topic: flow_events, depth: 2000 }
      flow_count: { topic: flow_count, depth: 2000 }
