# Benchmarks: figures and ratios against a reference measured in the same run.
ptg_executable(ptg_bench_msgs SOURCES msgs_bench.cpp DEPS ptg_msgs ptg_msgs_cv)
ptg_executable(ptg_bench_graph SOURCES graph_bench.cpp
               DEPS ptg_graph ptg::dep::yaml ptg_components)
ptg_executable(ptg_bench_runtime SOURCES runtime_bench.cpp
               DEPS ptg_runtime ptg_process ptg_components)
ptg_executable(ptg_bench_sim SOURCES sim_bench.cpp DEPS ptg_sim_scenario)
ptg_executable(ptg_bench_tracker SOURCES tracker_bench.cpp DEPS ptg_tracker_core)
# Ours against PCL's GroundBasedPeopleDetectionApp (about 11 s and 1 GB to compile: PCL's app
# is instantiated here only).
ptg_executable(ptg_bench_ground_based SOURCES ground_based_bench.cpp
               DEPS ptg_detector_core ptg_detector_hog ptg_sim_scenario ptg::dep::pcl)
target_compile_definitions(ptg_bench_ground_based PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# detector.users' core with its outlier removal's neighbours from the grid, from the k-d tree and
# PCL's StatisticalOutlierRemoval, on the simulated OR and on PCL's five_people.pcd.
ptg_executable(ptg_bench_users SOURCES users_bench.cpp
               DEPS ptg_detector_core ptg_geometry_core ptg_sim_scenario ptg::dep::pcl)
target_compile_definitions(ptg_bench_users PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# detector.topview_heads' core at 320x240 against the seed's iterative morphology.
ptg_executable(ptg_bench_topview SOURCES topview_bench.cpp DEPS ptg_detector_core)
# The ToF propagator: frame processing per flow method, ground truth against the delay, latency.
ptg_executable(ptg_bench_tof SOURCES tof_bench.cpp
               DEPS ptg_tof_core ptg_sim_scenario ptg::dep::opencv)
target_compile_definitions(ptg_bench_tof PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# marker.tag_detector's core with and without region-of-interest tracking against libapriltag on
# the full frame, on simulated FullHD frames of the robot's cube 0.5-5 m away; beside them the
# people detector that shares a camera's host (the goal: the tag detector is the faster).
ptg_executable(ptg_bench_tag SOURCES tag_bench.cpp
               DEPS ptg_marker_core ptg_detector_core ptg_detector_hog ptg_sim_scenario
                    ptg::dep::apriltag)
target_compile_definitions(ptg_bench_tag PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
