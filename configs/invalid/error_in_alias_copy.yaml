# tracker_süd is copied by an alias: its bad param is reported at the original and at the copy
# (the alias), each at its own line. Columns count characters, not bytes.
graph: bad
hosts: [master]
components:
  tracker_süd: &tracker { type: tracker.people, host: master, params: { rate_hz: fast }, inputs: { detections: detections } }
  tracker_nord: *tracker
