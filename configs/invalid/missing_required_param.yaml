graph: bad
hosts: [master]
components:
  counter:
    type: counter.flow
    host: master
    inputs: { tracks: tracks }
