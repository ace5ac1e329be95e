graph: bad
hosts: [master]
components:
  fuse_a:
    type: fusion.users
    host: master
    inputs: { users: users }
    outputs: { fused: fused }
  fuse_b:
    type: fusion.users
    host: master
    inputs: { users: fused }
    outputs: { fused: users }
