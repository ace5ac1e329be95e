# The multihost test's graph (tests/tools/multihost_test.sh fills in @REPORT@): a synthetic
# FullHD camera and its checker on the client; only the checker's small messages go to the master.
graph: multihost_test
dds: { domain: 44 }
hosts: [master, client1]
components:
  camera:
    type: util.image_source
    host: client1
    params: { fps: 30 }
    outputs: { image: camera/image }
  checker:
    type: util.image_check
    host: client1   # the checker
    inputs: { image: camera/image }
    outputs: { frames: camera/frames }
  frames:
    type: util.probe_sink
    host: master
    params: { report: "@REPORT@" }
    inputs: { probes: camera/frames }
