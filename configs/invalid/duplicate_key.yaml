graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    host: master
    inputs: { detections: detections }
