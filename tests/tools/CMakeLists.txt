# The ptgraph command line: what the README promises.
add_test(NAME ptgraph_version COMMAND ptgraph --version)
set_tests_properties(ptgraph_version PROPERTIES LABELS "tools;sanitize"
                     PASS_REGULAR_EXPRESSION "^ptgraph [0-9]+\\.[0-9]+\\.[0-9]+ \\(")
add_test(NAME ptgraph_help COMMAND ptgraph --help)
set_tests_properties(ptgraph_help PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "SYNOPSIS.*selfcheck.*EXIT STATUS")
add_test(NAME ptgraph_unknown_command COMMAND ptgraph frobnicate)
set_tests_properties(ptgraph_unknown_command PROPERTIES LABELS "tools" WILL_FAIL TRUE)
add_test(NAME ptgraph_unknown_command_message COMMAND ptgraph frobnicate)
set_tests_properties(ptgraph_unknown_command_message PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "unknown command 'frobnicate'")
add_test(NAME ptgraph_selfcheck_bad_option COMMAND ptgraph selfcheck --messages 0)
set_tests_properties(ptgraph_selfcheck_bad_option PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION
                     "selfcheck: --messages: expected an integer in 1..100000, got '0'")
add_test(NAME ptgraph_selfcheck COMMAND ptgraph selfcheck --messages 200)
set_tests_properties(ptgraph_selfcheck PROPERTIES LABELS "tools;runtime;sanitize" TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "selfcheck: OK: 200/200 messages")
foreach(t ptgraph_version ptgraph_help ptgraph_unknown_command ptgraph_unknown_command_message
          ptgraph_selfcheck_bad_option ptgraph_selfcheck)
  ptg_test_environment(${t} FASTDDS)
endforeach()
ptg_test(ptgraph_cli_test SOURCES cli_test.cpp DEPS ptg_process LABELS "tools;graph")
target_compile_definitions(ptgraph_cli_test PRIVATE PTG_PTGRAPH="$<TARGET_FILE:ptgraph>"
                           PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ptgraph_cli_test ptgraph)
# The option tables, and every command's --help page listing every option of its table.
ptg_test(cli_options_test
         SOURCES cli_options_test.cpp ${PROJECT_SOURCE_DIR}/tools/ptgraph/command_line.cpp
                 ${PROJECT_SOURCE_DIR}/tools/pteval/command_line.cpp
                 ${PROJECT_SOURCE_DIR}/tools/ptsim/command_line.cpp
                 ${PROJECT_SOURCE_DIR}/tools/ptfloor/command_line.cpp
         DEPS ptg_process ptg_cli LABELS "tools")
target_compile_definitions(cli_options_test PRIVATE PTG_PTGRAPH="$<TARGET_FILE:ptgraph>"
                           PTG_PTEVAL="$<TARGET_FILE:pteval>" PTG_PTSIM="$<TARGET_FILE:ptsim>"
                           PTG_PTFLOOR="$<TARGET_FILE:ptfloor>")
add_dependencies(cli_options_test ptgraph pteval ptsim ptfloor)
# Two hosts in network namespaces (root only; skipped otherwise): FullHD images stay on the
# client, the bytes on the veth are printed against the image bytes.
add_test(NAME runtime_multihost_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh $<TARGET_FILE:ptgraph>
                 ${PROJECT_SOURCE_DIR} 10)
set_tests_properties(runtime_multihost_test PROPERTIES LABELS "tools;runtime;multihost"
                     TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
ptg_test_environment(runtime_multihost_test FASTDDS)
# ptgraph run / status as separate processes on loopback.
ptg_test(runtime_run_test SOURCES run_test.cpp DEPS ptg_process LABELS "tools;runtime"
         TIMEOUT 180 FASTDDS)
target_compile_definitions(runtime_run_test PRIVATE PTG_PTGRAPH="$<TARGET_FILE:ptgraph>"
                           PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(runtime_run_test ptgraph)
# ptsim as a user runs it.
ptg_test(ptsim_cli_test SOURCES ptsim_test.cpp
         DEPS ptg_process ptg_record_core ptg_msgs ptg::dep::opencv LABELS "tools" TIMEOUT 300)
target_compile_definitions(ptsim_cli_test PRIVATE PTG_PTSIM="$<TARGET_FILE:ptsim>"
                           PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ptsim_cli_test ptsim)
# ptfloor as a user runs it.
ptg_test(ptfloor_cli_test SOURCES ptfloor_test.cpp DEPS ptg_process ptg_graph ptg::dep::eigen
         LABELS "tools" TIMEOUT 120)
target_compile_definitions(ptfloor_cli_test PRIVATE PTG_PTFLOOR="$<TARGET_FILE:ptfloor>"
                           PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ptfloor_cli_test ptfloor)
# The tracker's and the flow counter's accuracy goals, scored by pteval on the simulated scenes, and the flow counter killed
# mid-run. Alone on the machine: a loaded machine delays messages on the simulated clock.
ptg_test(accuracy_test SOURCES accuracy_test.cpp DEPS ptg_process ptg_record_core ptg_msgs
         LABELS "tools;accuracy" TIMEOUT 400 FASTDDS)
target_compile_definitions(accuracy_test PRIVATE PTG_PTGRAPH="$<TARGET_FILE:ptgraph>"
                           PTG_PTEVAL="$<TARGET_FILE:pteval>" PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(accuracy_test ptgraph pteval)
set_tests_properties(accuracy_test PROPERTIES RUN_SERIAL TRUE)
# pteval as a user runs it: the manual, and the errors that name what is wrong.
add_test(NAME pteval_help COMMAND pteval --help)
set_tests_properties(pteval_help PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "SYNOPSIS.*tracks.*flow.*em.*EXIT STATUS")
add_test(NAME pteval_missing_recording COMMAND pteval tracks /nonexistent/run.mcap)
set_tests_properties(pteval_missing_recording PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "pteval: .*/nonexistent/run.mcap")
add_test(NAME pteval_unknown_option COMMAND pteval tracks run.mcap --bogus 1)
set_tests_properties(pteval_unknown_option PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "tracks: unknown option '--bogus'")
add_test(NAME pteval_tracks_bad_exclude COMMAND pteval tracks run.mcap --exclude 10:00:05-10:00)
set_tests_properties(pteval_tracks_bad_exclude PROPERTIES LABELS "tools" PASS_REGULAR_EXPRESSION
                     "--exclude 10:00:05-10:00: expected FROM-TO as HH:MM:SS")
add_test(NAME pteval_flow_needs_zones COMMAND pteval flow run.mcap)
set_tests_properties(pteval_flow_needs_zones PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "--zones FILE is required")
# pteval poses: small recordings with known truth, estimates and tag detections.
ptg_test(pteval_poses_test SOURCES pteval_poses_test.cpp
         DEPS ptg_process ptg_record_core ptg_msgs ptg_eval_core ptg::dep::yaml LABELS "tools")
target_compile_definitions(pteval_poses_test PRIVATE PTG_PTEVAL="$<TARGET_FILE:pteval>")
add_dependencies(pteval_poses_test pteval)
# pteval tracks on recordings written by the test: the pieces of a run read as one.
ptg_test(pteval_tracks_test SOURCES pteval_tracks_test.cpp
         DEPS ptg_process ptg_record_core ptg_msgs LABELS "tools")
target_compile_definitions(pteval_tracks_test PRIVATE PTG_PTEVAL="$<TARGET_FILE:pteval>")
add_dependencies(pteval_tracks_test pteval)
# pteval tof: the ToF propagator on the simulated lab (seed 000's evaluation), a few seconds each.
set(PTG_TOF_LAB "${PROJECT_SOURCE_DIR}/configs/scenarios/tof_lab.yaml")
add_test(NAME pteval_tof_goals COMMAND pteval tof ${PTG_TOF_LAB} --camera tof_0 --delays 1
                                       --duration 8 --min-precision 0.9 --min-recall 0.8)
set_tests_properties(pteval_tof_goals PROPERTIES LABELS "tools" FAIL_REGULAR_EXPRESSION "pteval: "
                     PASS_REGULAR_EXPRESSION "subset 2: after the first.*\n1 +321 ")
add_test(NAME pteval_tof_not_tof COMMAND pteval tof ${PTG_TOF_LAB} --camera kinect)
set_tests_properties(pteval_tof_not_tof PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "camera 'kinect' is a kinect2, not a ToF camera")
add_test(NAME pteval_tof_bad_delay COMMAND pteval tof ${PTG_TOF_LAB} --camera tof_0 --delays 1,0)
set_tests_properties(pteval_tof_bad_delay PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "tof: --delays '0': each delay must be in")
# A goal it misses: subset 2's recall over the first 3 s at 1 s is 0.97 (simulated time, fixed).
add_test(NAME pteval_tof_below_goal COMMAND pteval tof ${PTG_TOF_LAB} --camera tof_0 --delays 1
                                            --duration 3 --min-recall 0.999)
set_tests_properties(pteval_tof_below_goal PROPERTIES LABELS "tools"
                     PASS_REGULAR_EXPRESSION "below the goal at delay 1 s: subset 2 recall")
# Hosts joining a run in network namespaces (root only; skipped otherwise): a late client takes
# the master's origin, a second process of a host is refused by name, a killed host rejoins.
add_test(NAME runtime_host_join_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/host_join_test.sh $<TARGET_FILE:ptgraph>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(runtime_host_join_test PROPERTIES LABELS "tools;runtime;multihost"
                     TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
ptg_test_environment(runtime_host_join_test FASTDDS)
# ptgraph spy on three network-namespace hosts running the demo graph (root only; skipped
# otherwise): hosts, topics against the plan, bandwidth per host pair against the veth counters,
# echo and its refusal of a heavy topic, check through a client's SIGKILL, and ddsperf and a plain
# Fast DDS program as foreign participants.
ptg_executable(spy_fast_peer SOURCES spy_fast_peer.cpp DEPS ptg_dds)
add_test(NAME spy_multihost_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spy_test.sh $<TARGET_FILE:ptgraph>
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:spy_fast_peer>)
set_tests_properties(spy_multihost_test PROPERTIES LABELS "tools;spy;multihost"
                     TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
ptg_test_environment(spy_multihost_test FASTDDS)
# ptgraph spy on bad input, on loopback with nothing running: empty domains of their own (a
# spy sees the others' participants), and the demo's domain with the tests that run it apart.
add_test(NAME spy_hosts_empty_domain COMMAND ptgraph spy hosts --domain 77 --wait 0.5 --loopback)
set_tests_properties(spy_hosts_empty_domain PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "nothing on DDS domain 77 \\(no participant discovered\\)")
add_test(NAME spy_echo_unknown_topic
         COMMAND ptgraph spy echo nosuch --domain 78 --wait 0.5 --loopback)
set_tests_properties(spy_echo_unknown_topic PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "spy echo: no writer of topic 'nosuch' has been discovered")
add_test(NAME spy_check_nothing_runs
         COMMAND ptgraph spy check ${PROJECT_SOURCE_DIR}/configs/demo.yaml --wait 0.5 --loopback)
set_tests_properties(spy_check_nothing_runs PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "broken: host client1: no heartbeat or status heard")
add_test(NAME spy_check_nothing_runs_exit
         COMMAND ptgraph spy check ${PROJECT_SOURCE_DIR}/configs/demo.yaml --wait 0.5 --loopback)
set_tests_properties(spy_check_nothing_runs_exit PROPERTIES LABELS "tools;spy" WILL_FAIL TRUE)
add_test(NAME spy_echo_bad_filter COMMAND ptgraph spy echo tracks --filter "x >" --domain 79)
set_tests_properties(spy_echo_bad_filter PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "--filter: filter condition 'x >': expected PATH OP VALUE")
add_test(NAME spy_snapshot_unknown_topic
         COMMAND ptgraph spy snapshot tof_top/fram --graph ${PROJECT_SOURCE_DIR}/configs/demo.yaml -o x.png)
set_tests_properties(spy_snapshot_unknown_topic PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "no topic 'tof_top/fram'; did you mean 'tof_top/frame'")
add_test(NAME spy_snapshot_small_type
         COMMAND ptgraph spy snapshot tracks --graph ${PROJECT_SOURCE_DIR}/configs/demo.yaml -o x.png)
set_tests_properties(spy_snapshot_small_type PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "a small type: `ptgraph spy echo tracks` prints it")
add_test(NAME spy_snapshot_no_writer
         COMMAND ptgraph spy snapshot tof_top/frame --graph ${PROJECT_SOURCE_DIR}/configs/demo.yaml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/spy_snapshot_no_writer.png --timeout 0.5)
set_tests_properties(spy_snapshot_no_writer PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "no writer of 'ptg/demo/client2/tof_top/frame' on this machine")
add_test(NAME spy_record_nothing
         COMMAND ptgraph spy record ${PROJECT_SOURCE_DIR}/configs/demo.yaml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/spy_record_nothing.mcap --wait 0.5 --loopback)
set_tests_properties(spy_record_nothing PROPERTIES LABELS "tools;spy"
                     PASS_REGULAR_EXPRESSION "nothing of graph demo to record here; nothing written")
foreach(t spy_hosts_empty_domain spy_echo_unknown_topic spy_check_nothing_runs
          spy_check_nothing_runs_exit spy_echo_bad_filter spy_snapshot_no_writer spy_record_nothing)
  ptg_test_environment(${t} FASTDDS)
endforeach()
set_tests_properties(spy_check_nothing_runs spy_check_nothing_runs_exit spy_snapshot_no_writer
                     spy_record_nothing PROPERTIES RUN_SERIAL TRUE)
