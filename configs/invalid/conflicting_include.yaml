# The rig and this graph both declare master (merged: the same host) and kinect1, but place it
# on different hosts, and give different domains.
graph: bad
include: include/rig.yaml
hosts: [master]
dds: { domain: 7 }
components:
  kinect1:
    type: sim.rgbd
    host: master
    params: { scenario: ../../scenarios/doorway.yaml, camera: kinect1 }
    outputs: { depth: kinect1/depth }
  heads:
    type: detector.topview_heads
    host: client1
    inputs: { depth: kinect1/depth }
    outputs: { detections: { topic: heads, external: true } }
