  graph: bad
hosts: [master]
components:
  tracker: { type: tracker.people, host: master, inputs: { detections: detections } }
