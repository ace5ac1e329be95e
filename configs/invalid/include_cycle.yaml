graph: bad
hosts: [master]
include: include_cycle_overlay.yaml
