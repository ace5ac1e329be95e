# The layering the build enforces: the families' dependencies as components/README.md documents
# them, and the include check refusing what a library does not declare.
add_test(NAME layering_test
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DROOT=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cmake)
set_tests_properties(layering_test PROPERTIES LABELS "graph;sanitize" TIMEOUT 60)
