# A deliberate loop: fuse_a reads what fuse_b writes, declared with feedback: true so that the
# validator accepts it (compare configs/invalid/cycle_without_feedback.yaml).
graph: feedback_loop
hosts: [master]
components:
  fuse_a:
    type: fusion.users
    host: master
    inputs:
      users: { topic: users, feedback: true }
    outputs: { fused: fused }
  fuse_b:
    type: fusion.users
    host: master
    inputs: { users: fused }
    outputs: { fused: users }
