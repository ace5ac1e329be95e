graph: bad
hosts: [master, client1]
components:
  tracker:
    type: tracker.people
    host: cleint1
    inputs: { detections: detections }
