graph: bad
hosts: [master]
components:
  tracker: { type: tracker.people, host: master, inputs: { detections: detections } }
...
  counter: { type: counter.flow, host: master, inputs: { tracks: tracks } }
