# Helpers for ptgraph's own targets: warnings as errors on our code only (generated code and
# third-party headers are compiled without -Werror), one include root for the whole tree.

add_library(ptg_warnings INTERFACE)
target_compile_options(ptg_warnings INTERFACE -Wall -Wextra -Werror -Wpedantic -Wshadow
                                              -Wnon-virtual-dtor -Wold-style-cast)
# GCC 12 reports -Wrestrict inside libstdc++'s string concatenation at -O2/-O3 where there is no
# overlap (GCC bug 105329, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ptg_warnings INTERFACE -Wno-restrict)
endif()
# Sanitizer instrumentation makes GCC's -Wmaybe-uninitialized report std::variant and
# std::optional members that are initialised (the GCC manual warns of false positives with
# -fsanitize). The Release build keeps the warning.
if(PTG_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(ptg_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

# Sources include each other relative to the repository root ("graph/dds/participant.hpp"),
# generated code relative to ${PTG_GENERATED_DIR} ("idl/fastdds/perception.h").
set(PTG_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)

# ptg_library(NAME SOURCES... [HEADERS...] [DEPS targets...] [PRIVATE_DEPS targets...]): a
# static library of our own code.
# HEADERS: headers without a source of their name in a folder shared by several libraries
# (Layering.cmake: each include is checked against the libraries it may reach).
function(ptg_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES} ${ARG_HEADERS})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ptg_warnings ${ARG_PRIVATE_DEPS})
  ptg_layering_add(${name} SOURCES ${ARG_SOURCES} HEADERS ${ARG_HEADERS})
endfunction()

# ptg_executable(NAME SOURCES... [DEPS targets...])
function(ptg_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ptg_warnings ${ARG_DEPS})
endfunction()

# ptg_test_environment(TEST [FASTDDS]): the environment every test runs with. Under the sanitizer
# build: leaks and UB abort the test. FASTDDS: the test loads Fast DDS, whose Debian build
# (2.9.1) deletes a StatisticsReaderImpl through a base of another size; ASan cannot suppress
# that one report by location, so the new/delete size check is off for those tests only.
function(ptg_test_environment test)
  cmake_parse_arguments(ARG "FASTDDS" "" "" ${ARGN})
  set(env "PTG_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
  if(PTG_SANITIZE)
    set(asan "detect_leaks=1:abort_on_error=1:strict_string_checks=1")
    if(ARG_FASTDDS)
      string(APPEND asan ":new_delete_type_mismatch=0")
    endif()
    list(APPEND env "ASAN_OPTIONS=${asan}" "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
  set_tests_properties(${test} PROPERTIES ENVIRONMENT "${env}")
endfunction()

# ptg_test(NAME SOURCES... [DEPS targets...] [LABELS labels...] [TIMEOUT s] [FASTDDS]): a
# GoogleTest executable registered with ctest. Label "sanitize" marks the tests CI also runs under
# ASan + UBSan.
function(ptg_test name)
  cmake_parse_arguments(ARG "FASTDDS" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  ptg_executable(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} ptg::dep::gtest_main)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  if(ARG_FASTDDS)
    ptg_test_environment(${name} FASTDDS)
  else()
    ptg_test_environment(${name})
  endif()
endfunction()
