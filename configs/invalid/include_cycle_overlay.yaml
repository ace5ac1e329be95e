# Included by include_cycle.yaml, and includes it back.
include: [include_cycle.yaml]
