# Fast DDS <-> Cyclone DDS interop between two processes on loopback, checked by content.
ptg_executable(interop_fast_peer SOURCES fast_peer.cpp DEPS ptg_dds ptg_test_support)
ptg_executable(interop_cyclone_peer SOURCES cyclone_peer.cpp DEPS ptg_msgs_cyclone ptg_test_support)
# Cyclone's generated C headers are not -Wpedantic/-Wold-style-cast clean in C++.
target_compile_options(interop_cyclone_peer PRIVATE -Wno-old-style-cast -Wno-pedantic
                       -Wno-missing-field-initializers)

ptg_test(interop_test SOURCES interop_test.cpp DEPS ptg_process LABELS "interop;sanitize" FASTDDS
         TIMEOUT 300)
target_compile_definitions(interop_test PRIVATE
  PTG_FAST_PEER="$<TARGET_FILE:interop_fast_peer>"
  PTG_CYCLONE_PEER="$<TARGET_FILE:interop_cyclone_peer>")
add_dependencies(interop_test interop_fast_peer interop_cyclone_peer)
