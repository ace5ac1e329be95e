# A rig file: the hosts and the cameras of one room. Valid alone; included by
# ../conflicting_include.yaml.
graph: rig
hosts: [master, client1]
dds: { domain: 5 }
components:
  kinect1:
    type: sim.rgbd
    host: client1
    params: { scenario: ../../scenarios/doorway.yaml, camera: kinect1 }
    outputs: { depth: kinect1/depth }
