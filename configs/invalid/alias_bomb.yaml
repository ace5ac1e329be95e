# Each alias repeats the anchor before it ten times: a few lines that a reader walking the tree
# would meet as 111111 values.
graph: bad
hosts: [master]
components:
  tracker:
    type: tracker.people
    host: master
    inputs: { detections: detections }
    params:
      l0: &l0 [x, x, x, x, x, x, x, x, x, x]
      l1: &l1 [*l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0, *l0]
      l2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]
      l3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]
      l4: [*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]
