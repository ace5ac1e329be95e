graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    params: { rate_hz: 500 }
    inputs: { detections: detections }
