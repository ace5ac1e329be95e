# ptgraph: one build for everything, Debian 12 packages only (see tools/setup).
cmake_minimum_required(VERSION 3.25)
# C is needed too: PCL's VTK config fails to configure with CXX alone.
project(ptgraph VERSION 0.1.0 DESCRIPTION "DDS dataflow graph for people and robot tracking"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release, Debug or RelWithDebInfo" FORCE)
endif()

option(PTG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PTG_BUILD_TESTS "Build the tests" ON)
option(PTG_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(PTG_FUZZ "Build libFuzzer targets (clang only; see tests/fuzz/README.md)" OFF)

find_program(PTG_CCACHE ccache)
if(PTG_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${PTG_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PTG_CCACHE})
endif()

if(PTG_SANITIZE)
  # Everything, generated code and tests included, so that a report points at the real culprit.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(tools/cmake/Dependencies.cmake)
include(tools/cmake/Layering.cmake)
include(tools/cmake/Targets.cmake)

if(PTG_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(graph)
add_subdirectory(tools)
if(PTG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
ptg_layering_finish()
include(tools/cmake/Package.cmake)
if(PTG_FUZZ)
  ptg_executable(graph_loader_fuzz SOURCES tests/fuzz/graph_loader_fuzz.cpp DEPS ptg_graph)
  target_compile_options(graph_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(graph_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
