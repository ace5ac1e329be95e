# Tests. Label "sanitize": also run under ASan + UBSan by CI (tools/test).
add_library(ptg_test_support INTERFACE)
target_include_directories(ptg_test_support INTERFACE ${PROJECT_SOURCE_DIR})

add_subdirectory(idl)
add_subdirectory(msgs)
add_subdirectory(graph)
add_subdirectory(components)
add_subdirectory(tools)
add_subdirectory(interop)
add_subdirectory(fuzz)
add_subdirectory(layering)
add_subdirectory(deploy)
