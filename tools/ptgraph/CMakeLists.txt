# The version header is written at build time (tools/cmake/GitVersion.cmake), so that it names
# the revision each build comes from, not the one of the first configure.
set(version_header ${PTG_GENERATED_DIR}/tools/ptgraph/version.hpp)
add_custom_target(ptgraph_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in -DOUT=${version_header}
          -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${PROJECT_SOURCE_DIR}/tools/cmake/GitVersion.cmake
  BYPRODUCTS ${version_header}
  COMMENT "" VERBATIM)

# command_line.cpp (the option tables and the manual) is compiled into tests/tools too, which read
# what each command declares.
ptg_executable(ptgraph SOURCES main.cpp command_line.cpp graph_commands.cpp run_commands.cpp
               spy_commands.cpp snapshot_files.cpp deploy_commands.cpp
               DEPS ptg_spy ptg_deploy ptg_cli ptg_selfcheck ptg_graph ptg_runtime ptg_process ptg_components
                    ptg::dep::opencv ptg_record_core)
target_include_directories(ptgraph PRIVATE ${PTG_GENERATED_DIR})
add_dependencies(ptgraph ptgraph_version)
