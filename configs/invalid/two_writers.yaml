graph: bad
hosts: [master]
components:
  tracker_a:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    outputs: { tracks: tracks }
  tracker_b:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    outputs: { tracks: tracks }
