# Benchmarks: figures and ratios against a reference measured in the same run.
ptg_executable(ptg_bench_msgs SOURCES msgs_bench.cpp DEPS ptg_msgs ptg_msgs_cv)
ptg_executable(ptg_bench_graph SOURCES graph_bench.cpp
               DEPS ptg_graph ptg::dep::yaml "$<LINK_LIBRARY:WHOLE_ARCHIVE,ptg_components>")
ptg_executable(ptg_bench_runtime SOURCES runtime_bench.cpp
               DEPS ptg_runtime ptg_process "$<LINK_LIBRARY:WHOLE_ARCHIVE,ptg_components>")
ptg_executable(ptg_bench_sim SOURCES sim_bench.cpp DEPS ptg_sim_scenario)
ptg_executable(ptg_bench_tracker SOURCES tracker_bench.cpp DEPS ptg_tracker_core)
