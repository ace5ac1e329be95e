graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    params: { rate_hx: 30 }
    inputs: { detections: detections }
