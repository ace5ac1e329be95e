graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.peopel
    host: master
