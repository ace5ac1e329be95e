# The simulated demo: two client hosts, each with a simulated Kinect and the people detector
# next to it; the master fuses the detections into tracks and counts people through a doorway.
# Only Detections, Tracks and flow messages cross the LAN.
graph: demo
dds: { domain: 42 }
hosts: [master, client1, client2]
lan:
  budget_mbps: 100
  # forbid: defaults to every image, depth image, point cloud and ToF frame type
frames:
  calibration: ../calibration/doorway.yaml   # the cameras' poses, relative to this file

replicate:
  - count: 2
    components:
      kinect{i}:
        type: sim.rgbd
        host: client{i}
        params: { camera: "kinect{i}", scenario: configs/scenarios/doorway.yaml }
        outputs:
          cloud: kinect{i}/points    # {i} inside { } flow mappings must be quoted: "kinect{i}/points"
      detector{i}:
        type: detector.ground_based
        host: client{i}
        inputs:
          cloud: kinect{i}/points
        outputs: { detections: detections }

components:
  tracker:
    type: tracker.people
    host: master
    params: { rate_hz: 30, gate_m: 1.0 }
    inputs: { detections: detections }
    outputs: { tracks: tracks }
  counter:
    type: counter.flow
    host: master
    params: { zones: configs/zones/doorway.yaml }
    inputs: { tracks: tracks }
    outputs:   # read by the operators' dashboard, outside this graph
      events: { topic: flow/events, external: true }
      count: { topic: flow/count, external: true }
