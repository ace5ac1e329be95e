graph: bad
hosts: [master, client1]
components:
  kinect1:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/doorway.yaml, camera: kinect1 }
    outputs: { cloud: kinect1/points }
  detector1:
    type: detector.ground_based
    host: master
    inputs: { cloud: kinect1/points }
    outputs: { detections: detections }
