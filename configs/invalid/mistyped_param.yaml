graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    params: { rate_hz: fast, max_tracks: 2.5 }
    inputs: { detections: detections }
