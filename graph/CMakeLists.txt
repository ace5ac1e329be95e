# graph/: the only part of ptgraph that talks to DDS.

# DDS entities (Fast DDS): participants, typed writers and readers.
ptg_library(ptg_dds SOURCES dds/participant.cpp dds/reference.cpp DEPS ptg_msgs ptg_msgs_pubsub ptg::dep::fastdds)

# `ptgraph selfcheck`: a message to another process and back.
ptg_library(ptg_selfcheck SOURCES selfcheck/selfcheck.cpp PRIVATE_DEPS ptg_dds ptg_process)

# Child processes: the self-check's echo, `run --local`, multi-process tests.
ptg_library(ptg_process SOURCES process/child_process.cpp)

# Graph files: loader (YAML), validator, planner, schema, the README tables. No DDS. The
# diagnostics are every file reader's (components/files).

ptg_library(ptg_graph
  SOURCES model/json.cpp model/message_kinds.cpp model/names.cpp model/wire_names.cpp loader/loader.cpp loader/node_reader.cpp loader/calibration.cpp loader/inventory.cpp
          validate/validator.cpp plan/planner.cpp plan/dot.cpp schema/schema.cpp docs/contract_tables.cpp check.cpp
  HEADERS model/clock_limit.hpp model/diagnostics.hpp model/fnv1a.hpp model/graph_document.hpp
          model/resolved_graph.hpp
  DEPS ptg_component_api ptg_files
  PRIVATE_DEPS ptg_msgs ptg_files_yaml)

# `ptgraph deploy` and `ptgraph preflight`: what goes to which host (files, components,
# release), the Ansible files that push and start it, the probe graph and its verdicts. No DDS,
# no ssh.
ptg_library(ptg_deploy SOURCES deploy/deploy_plan.cpp deploy/ansible.cpp deploy/preflight.cpp
            DEPS ptg_graph PRIVATE_DEPS ptg_files_yaml)

# What a component sees of what runs it (Setup, Context, port checks, transforms, the clock),
# shared by the host runtime and the harness. No DDS, no threads.
ptg_library(ptg_runtime_core SOURCES runtime/component_slot.cpp runtime/transform_buffer.cpp
                                   runtime/clock.cpp
            DEPS ptg_graph ptg_component_api ptg_msgs ptg::dep::eigen)

# The host runtime: thread pool, strands, drop-oldest input ports, DDS bindings, timers, health.
ptg_library(ptg_runtime SOURCES runtime/executor.cpp runtime/edge_policy.cpp
                              runtime/clock_offset.cpp runtime/latency.cpp
                              runtime/status_table.cpp runtime/liveness.cpp runtime/type_ops.cpp
                              runtime/status_monitor.cpp runtime/host_runtime.cpp
                              runtime/runtime_binding.cpp runtime/runtime_scheduling.cpp
                              runtime/runtime_health.cpp
            HEADERS runtime/host_runtime_impl.hpp runtime/local_bus.hpp
            DEPS ptg_runtime_core ptg_graph ptg_dds ptg_component_api ptg_msgs ptg::dep::threads
                 ptg::dep::eigen)

# The deterministic harness of component tests: a graph's components on one thread, a manual
# clock, topics in memory. No DDS.
ptg_library(ptg_harness SOURCES harness/graph_harness.cpp DEPS ptg_runtime_core)

# The spy (`ptgraph spy`): Cyclone DDS's C API through the catalog's idlc types, the rig view and
# the reports its commands print.
# `spy snapshot` reads a heavy topic through Fast DDS's shared memory, on the writer's host.
ptg_library(ptg_spy SOURCES spy/rig_view.cpp spy/domain_watch.cpp spy/report_text.cpp
                            spy/reports.cpp spy/bandwidth.cpp spy/check.cpp spy/top.cpp
                            spy/echo.cpp spy/snapshot.cpp
            DEPS ptg_graph ptg_msgs
            PRIVATE_DEPS ptg_msgs_cyclone ptg::dep::cyclonedds ptg_dds)
