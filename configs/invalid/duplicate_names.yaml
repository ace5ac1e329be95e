graph: bad
hosts: [master, client1, client2]
replicate:
  - count: 2
    components:
      tracker{i}:
        type: tracker.people
        host: master
        inputs: { detections: detections }
components:
  tracker2:
    type: tracker.people
    host: master
    inputs: { detections: detections }
