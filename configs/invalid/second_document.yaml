graph: bad
hosts: [master]
components:
  tracker: { type: tracker.people, host: master, inputs: { detections: detections } }
---
# Meant as more of the same graph, but YAML reads a second document here.
components:
  counter: { type: counter.flow, host: master, inputs: { tracks: tracks } }
