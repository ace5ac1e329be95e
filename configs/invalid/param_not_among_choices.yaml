graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    params: { association: hungarain }
    inputs: { detections: detections }
