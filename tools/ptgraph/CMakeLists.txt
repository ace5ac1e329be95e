execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE PTG_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR PTG_GIT_DESCRIBE STREQUAL "")
  set(PTG_GIT_DESCRIBE "unknown")
endif()
configure_file(version.hpp.in ${PTG_GENERATED_DIR}/tools/ptgraph/version.hpp @ONLY)

# command_line.cpp (the option tables and the manual) is compiled into tests/tools too, which read
# what each command declares.
ptg_executable(ptgraph SOURCES main.cpp command_line.cpp graph_commands.cpp run_commands.cpp
               spy_commands.cpp snapshot_files.cpp
               DEPS ptg_spy ptg_cli ptg_selfcheck ptg_graph ptg_runtime ptg_process ptg_components
                    ptg::dep::opencv ptg_record_core)
target_include_directories(ptgraph PRIVATE ${PTG_GENERATED_DIR})
