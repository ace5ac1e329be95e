# tools/bench/veth_bench.sh: FullHD frames deliberately sent across hosts, to measure what the
# LAN path costs (never do this in a real graph: lan.forbid exists to stop it).
graph: veth_bench
dds: { domain: 45 }
hosts: [master, client1]
lan:
  budget_mbps: 100000
  forbid: []
components:
  camera:
    type: util.image_source
    host: client1
    params: { fps: 30 }
    outputs: { image: { topic: camera/image, reliable: @RELIABLE@ } }
  checker:
    type: util.image_check
    host: master
    inputs: { image: { topic: camera/image, reliable: @RELIABLE@ } }
    outputs: { frames: camera/frames }
  frames:
    type: util.probe_sink
    host: master
    params: { report: "@REPORT@" }
    inputs: { probes: camera/frames }
