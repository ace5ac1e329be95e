graph: bad
hosts: [master]
dds: { domain: "42" }
replicate:
  - count: "2"
    components:
      tracker{i}:
        type: tracker.people
        host: master
        inputs: { detections: { topic: detections, depth: "10" } }
        outputs: { tracks: "tracks{i}" }
