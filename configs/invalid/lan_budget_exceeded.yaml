graph: bad
hosts: [master, client1]
lan:
  budget_mbps: 1
  forbid: []
components:
  kinect1:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/doorway.yaml, camera: kinect1 }
    outputs: { depth: kinect1/depth }
  heads:
    type: detector.topview_heads
    host: master
    inputs: { depth: kinect1/depth }
    outputs: { detections: detections }
