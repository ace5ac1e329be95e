# graph/: the only part of ptgraph that talks to DDS.

# DDS entities (Fast DDS): participants, typed writers and readers.
ptg_library(ptg_dds SOURCES dds/participant.cpp dds/reference.cpp DEPS ptg_msgs ptg_msgs_pubsub ptg::dep::fastdds)

# `ptgraph selfcheck`: a message to another process and back.
ptg_library(ptg_selfcheck SOURCES selfcheck/selfcheck.cpp PRIVATE_DEPS ptg_dds ptg_process)

# Child processes: the self-check's echo, `run --local`, multi-process tests.
ptg_library(ptg_process SOURCES process/child_process.cpp)

# Graph files: diagnostics, loader (YAML), validator, planner. No DDS.
# Compiler-style diagnostics, shared with every other file format (scenarios, calibration).
ptg_library(ptg_diagnostics SOURCES model/diagnostics.cpp)

ptg_library(ptg_graph
  SOURCES model/json.cpp model/message_kinds.cpp loader/loader.cpp loader/calibration.cpp loader/inventory.cpp
          validate/validator.cpp plan/planner.cpp plan/dot.cpp schema/schema.cpp check.cpp
  DEPS ptg_component_api ptg_diagnostics
  PRIVATE_DEPS ptg_msgs ptg::dep::yaml)

# Runtime execution: thread pool, strands, drop-oldest input ports and the host runtime that runs a graph's components (issue 4).
ptg_library(ptg_runtime SOURCES runtime/executor.cpp runtime/transform_buffer.cpp
                              runtime/edge_policy.cpp runtime/clock_offset.cpp
                              runtime/latency.cpp runtime/status_table.cpp runtime/liveness.cpp
                              runtime/clock.cpp runtime/type_ops.cpp runtime/status_monitor.cpp
                              runtime/host_runtime.cpp
            DEPS ptg_graph ptg_dds ptg_component_api ptg_msgs ptg::dep::threads ptg::dep::eigen)
