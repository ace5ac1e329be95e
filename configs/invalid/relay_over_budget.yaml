# 1000 probes a second of 1 MB each, made on client1, relayed on client1, read on master: the
# relay passes its input's traffic on, so the LAN budget sees the 8 Gbit/s.
graph: bad
hosts: [master, client1]
components:
  source:
    type: util.probe_source
    host: client1
    params: { rate_hz: 1000, payload_bytes: 1000000 }
    outputs: { probes: probes }
  relay:
    type: util.relay
    host: client1
    inputs: { in: probes }
    outputs: { out: relayed }
  sink:
    type: util.probe_sink
    host: master
    inputs: { probes: relayed }
