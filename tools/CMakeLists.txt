add_subdirectory(ptgraph)
if(PTG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
