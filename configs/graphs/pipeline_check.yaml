# A rig check that runs without cameras: a synthetic FullHD camera on the client with its
# checker next to it (the images never leave the client), a numbered probe stream relayed from
# the client to the master, and a sink on the master that checks order and completeness.
# `ptgraph run configs/graphs/pipeline_check.yaml --local` runs both hosts on this machine.
graph: pipeline_check
dds: { domain: 43 }
hosts: [master, client1]
lan:
  budget_mbps: 100
frames:
  calibration: ../calibration/pipeline_check.yaml   # relative to this file

components:
  camera:
    type: util.image_source
    host: client1
    params: { fps: 30, frame: camera }
    outputs: { image: camera/image }
  camera_check:
    type: util.image_check
    host: client1
    inputs: { image: camera/image }
    outputs: { frames: camera/frames }
  probes:
    type: util.probe_source
    host: client1
    params: { rate_hz: 100 }
    outputs: { probes: probes/raw }
  relay:
    type: util.relay
    host: client1
    inputs: { in: probes/raw }
    outputs: { out: probes/relayed }
  sink:
    type: util.probe_sink
    host: master
    inputs: { probes: probes/relayed }
  frame_sink:
    type: util.probe_sink
    host: master
    inputs: { probes: camera/frames }
