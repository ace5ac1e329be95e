graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    inputs: { detections: detections }
