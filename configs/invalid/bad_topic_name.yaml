graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    inputs: { detections: "people detections" }
    outputs: { tracks: /tracks }
  counter:
    type: counter.flow
    host: master
    params: { zones: ../zones/doorway.yaml }
    inputs: { tracks: "" }
    outputs: { events: flow/, count: flow//count }
