# People-flow counting at a doorway (seed 003): one top-view depth camera on an embedded board,
# which detects heads, tracks them and counts crossings itself; only counts and events leave it.
graph: doorway_counter
dds: { domain: 23 }
hosts: [door, master]
lan:
  budget_mbps: 10
frames:
  calibration: ../calibration/doorway.yaml   # `ptsim calibration configs/scenarios/doorway.yaml`

components:
  ceiling_camera:
    type: sim.rgbd
    host: door
    params: { camera: ceiling, scenario: configs/scenarios/doorway.yaml }
    outputs: { depth: door/depth, camera_info: door/camera_info }
  heads:
    type: detector.topview_heads
    host: door
    params:
      h_m: 0.15
      min_height_m: 1.0
      camera: ceiling   # the scenario's name
      # The wall and the lintel (configs/scenarios/doorway.yaml) with 5 cm around them: their
      # tops are nearer the camera than it measures, and the edges of the door frame would
      # otherwise be heads.
      exclude: "-0.05 2.875 0 2.45 3.125 2.9; 3.55 2.875 0 6.05 3.125 2.9; 2.35 2.875 2.05 3.65 3.125 2.9"
    inputs: { depth: door/depth, camera_info: door/camera_info }
    outputs: { detections: door/heads }
  tracker:
    type: tracker.people
    host: door
    params: { rate_hz: 30, association: greedy }
    inputs: { detections: door/heads }
    outputs: { tracks: door/tracks }
  counter:
    type: counter.flow
    host: door
    params: { zones: configs/zones/doorway.yaml }
    inputs: { tracks: door/tracks }
    outputs:
      events: { topic: door/flow_events, external: true }
      count: { topic: door/flow_count, external: true }
  dashboard_tracks:
    type: counter.flow
    host: master
    params: { zones: configs/zones/doorway.yaml, rate_hz: 0.2 }
    inputs: { tracks: door/tracks }
    outputs: { count: { topic: master/flow_count, external: true } }
