ptg_test(graph_dds_test SOURCES dds_test.cpp DEPS ptg_dds LABELS "runtime;sanitize" TIMEOUT 300 FASTDDS)
