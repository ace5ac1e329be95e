graph: bad
hosts: [master, 7]
components:
  tracker:
    type: tracker.people
    host: 7
    inputs: { detections: detections }
    params: { association: 1 }
