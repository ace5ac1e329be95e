add_subdirectory(ptgraph)
