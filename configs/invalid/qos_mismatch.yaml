graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    inputs:
      detections: { topic: dets, depth: 5 }
    outputs:
      tracks: { topic: tracks, reliable: false }
  counter:
    type: counter.flow
    host: master
    params: { zones: configs/zones/doorway.yaml }
    inputs:
      tracks: { topic: tracks, depth: 0 }
    outputs: { count: { topic: flow/count, external: true } }
  counter2:
    type: counter.flow
    host: master
    params: { zones: configs/zones/doorway.yaml }
    inputs:
      tracks: tracks
    outputs: { count: { topic: flow/count2, external: true } }
