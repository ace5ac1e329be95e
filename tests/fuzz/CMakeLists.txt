# The graph loader's fuzz target: replayed by ctest everywhere, libFuzzer with clang on request.
ptg_test(graph_loader_replay_test SOURCES replay_test.cpp graph_loader_fuzz.cpp
         DEPS ptg_graph LABELS "graph;sanitize" TIMEOUT 600)
target_compile_definitions(graph_loader_replay_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
