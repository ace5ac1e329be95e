ptg_test(graph_dds_test SOURCES dds_test.cpp DEPS ptg_dds LABELS "runtime;sanitize" TIMEOUT 300 FASTDDS)
ptg_test(graph_loader_test SOURCES loader_test.cpp DEPS ptg_graph LABELS "graph;sanitize")
ptg_test(graph_golden_test SOURCES golden_test.cpp
         DEPS ptg_graph ptg_components LABELS "graph;sanitize")
target_compile_definitions(graph_golden_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(graph_schema_test SOURCES schema_test.cpp
         DEPS ptg_graph ptg_process ptg_components
         LABELS "graph" TIMEOUT 300)
target_compile_definitions(graph_schema_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(graph_registry_test SOURCES registry_test.cpp
         DEPS ptg_graph ptg_components LABELS "graph;sanitize")
target_compile_definitions(graph_registry_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(runtime_executor_test SOURCES executor_test.cpp DEPS ptg_runtime
         LABELS "runtime;sanitize")
ptg_test(runtime_transform_test SOURCES transform_buffer_test.cpp DEPS ptg_runtime
         LABELS "runtime;sanitize")
ptg_test(runtime_edge_policy_test SOURCES edge_policy_test.cpp DEPS ptg_runtime LABELS "runtime")
ptg_test(runtime_local_bus_test SOURCES local_bus_test.cpp DEPS ptg_runtime
         LABELS "runtime;sanitize")
ptg_test(runtime_clock_offset_test SOURCES clock_offset_test.cpp DEPS ptg_runtime
         LABELS "runtime;sanitize")
ptg_test(runtime_latency_test SOURCES latency_test.cpp DEPS ptg_runtime LABELS "runtime;sanitize")
ptg_test(runtime_status_table_test SOURCES status_table_test.cpp DEPS ptg_runtime LABELS "runtime")
ptg_test(runtime_liveness_test SOURCES liveness_test.cpp DEPS ptg_runtime LABELS "runtime;sanitize")
ptg_test(runtime_host_test SOURCES host_runtime_test.cpp
         DEPS ptg_runtime ptg_components
         LABELS "runtime;sanitize" TIMEOUT 300 FASTDDS)
ptg_test(runtime_hosts_test SOURCES host_runtime_hosts_test.cpp
         DEPS ptg_runtime ptg_components
         LABELS "runtime;sanitize" TIMEOUT 300 FASTDDS)
ptg_test(graph_calibration_test SOURCES calibration_test.cpp DEPS ptg_graph LABELS "graph;sanitize")
ptg_test(graph_inventory_test SOURCES inventory_test.cpp DEPS ptg_graph LABELS "graph;sanitize")
# The deterministic harness of component tests (graph/harness): no DDS, a manual clock.
ptg_test(graph_harness_test SOURCES harness_test.cpp
         DEPS ptg_harness ptg_components LABELS "graph;sanitize")
ptg_test(graph_host_bindings_test SOURCES host_bindings_test.cpp
         DEPS ptg_graph ptg_components LABELS "graph;sanitize")
target_compile_definitions(graph_host_bindings_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The README tables of ports and params, generated from the contracts.
ptg_test(graph_readme_tables_test SOURCES readme_tables_test.cpp
         DEPS ptg_graph ptg_test_support ptg_components
         LABELS "graph;sanitize")
target_compile_definitions(graph_readme_tables_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Graph files as users write and combine them: includes that merge, pass-through traffic, names.
ptg_test(graph_files_test SOURCES graph_files_test.cpp
         DEPS ptg_graph ptg_components LABELS "graph;sanitize")
target_compile_definitions(graph_files_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The spy's rig model, reports, echo decoding and filters (no DDS); fuzzed CDR under ASan.
ptg_test(graph_spy_reports_test SOURCES spy_reports_test.cpp DEPS ptg_spy LABELS "graph;spy;sanitize")
ptg_test(graph_deploy_plan_test SOURCES deploy_plan_test.cpp DEPS ptg_deploy ptg_components
         LABELS "graph;deploy;sanitize")
ptg_test(graph_preflight_test SOURCES preflight_test.cpp DEPS ptg_deploy ptg_components
         LABELS "graph;deploy;sanitize")
