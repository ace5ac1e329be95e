graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    outputs: { tracks: tracks }
