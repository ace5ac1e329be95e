ptg_test(components_util_core_test SOURCES util_core_test.cpp DEPS ptg_util_core
         LABELS "components;sanitize")
ptg_test(components_sim_core_test SOURCES sim_core_test.cpp
         DEPS ptg_sim_scenario ptg::dep::apriltag LABELS "components;sanitize" TIMEOUT 300)
target_compile_definitions(components_sim_core_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_record_core_test SOURCES record_core_test.cpp DEPS ptg_record_core
         LABELS "components;sanitize")
ptg_test(components_record_replay_test SOURCES record_replay_test.cpp
         DEPS ptg_harness ptg_record_core ptg_components
         LABELS "components;sanitize" TIMEOUT 300)
target_compile_definitions(components_record_replay_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_sim_test SOURCES sim_components_test.cpp
         DEPS ptg_harness ptg_record_core ptg_sim_scenario ptg_components
         LABELS "components;sanitize" TIMEOUT 300)
target_compile_definitions(components_sim_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_source_test SOURCES source_test.cpp
         DEPS ptg_source_io ptg_harness ptg_record_core ptg::dep::opencv
              ptg_components
         LABELS "components;sanitize" TIMEOUT 300)
target_compile_definitions(components_source_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_openni2_test SOURCES openni2_test.cpp DEPS ptg_source_io LABELS "components")
ptg_test(components_tracker_core_test SOURCES tracker_core_test.cpp DEPS ptg_tracker_core
         LABELS "components;sanitize")
ptg_test(components_counter_core_test SOURCES counter_core_test.cpp DEPS ptg_counter_core
         LABELS "components;sanitize")
ptg_test(components_eval_core_test SOURCES eval_core_test.cpp DEPS ptg_eval_core
         LABELS "components;sanitize")
ptg_test(components_tracker_em_test SOURCES tracker_em_test.cpp DEPS ptg_tracker_core
         LABELS "components;sanitize")
ptg_test(components_tracker_counter_test SOURCES tracker_counter_test.cpp
         DEPS ptg_harness ptg_record_core ptg_components
         LABELS "components;sanitize" TIMEOUT 300)
target_compile_definitions(components_tracker_counter_test PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_detector_ground_based_test SOURCES detector_ground_based_test.cpp
         DEPS ptg_detector_core ptg_detector_hog ptg_sim_scenario ptg_source_io
         LABELS "components;sanitize")
target_compile_definitions(components_detector_ground_based_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_detector_topview_test
         SOURCES detector_topview_test.cpp detector_ground_plane_test.cpp
         DEPS ptg_detector_core LABELS "components;sanitize")
ptg_test(components_detector_users_test SOURCES detector_users_test.cpp DEPS ptg_detector_core
         LABELS "components;sanitize")
ptg_test(components_fusion_users_test SOURCES fusion_users_test.cpp DEPS ptg_fusion_core
         LABELS "components;sanitize")
ptg_test(components_util_kd_tree_test SOURCES util_kd_tree_test.cpp DEPS ptg_geometry_core
         LABELS "components;sanitize")
ptg_test(components_util_organised_outlier_test SOURCES util_organised_outlier_test.cpp
         DEPS ptg_geometry_core LABELS "components;sanitize")
ptg_test(components_detector_components_test SOURCES detector_components_test.cpp
         DEPS ptg_harness ptg_record_core ptg_components
         LABELS "components" TIMEOUT 300)
target_compile_definitions(components_detector_components_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_tof_background_test SOURCES tof_background_test.cpp DEPS ptg_tof_background
         LABELS "components;sanitize")
ptg_test(components_tof_propagator_test SOURCES tof_propagator_test.cpp DEPS ptg_tof_core
         LABELS "components;sanitize" TIMEOUT 300)
ptg_test(components_tof_accuracy_test SOURCES tof_accuracy_test.cpp
         DEPS ptg_tof_replay ptg_sim_scenario LABELS "components" TIMEOUT 300)
target_compile_definitions(components_tof_accuracy_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ptg_test(components_tof_components_test SOURCES tof_components_test.cpp
         DEPS ptg_harness ptg_record_core ptg_eval_core ptg_components
         LABELS "components" TIMEOUT 300)
target_compile_definitions(components_tof_components_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# marker.tag_detector's core: AprilTag's photos (../shared/data), rendered poses, ROI tracking.
ptg_test(components_marker_tag_detector_test SOURCES marker_tag_detector_test.cpp
         DEPS ptg_marker_core ptg::dep::apriltag ptg::dep::opencv LABELS "components;sanitize")
target_compile_definitions(components_marker_tag_detector_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# marker.fusion's core: the cube model and its file, the two Kalman levels, outliers, odometry.
ptg_test(components_marker_fusion_test SOURCES marker_fusion_test.cpp
         DEPS ptg_marker_fusion ptg_marker_model LABELS "components;sanitize")
# marker.tag_detector and marker.fusion on the harness: poses against the truth, bad input.
ptg_test(components_marker_components_test SOURCES marker_components_test.cpp
         DEPS ptg_harness ptg_record_core ptg_eval_core ptg_components
         LABELS "components" TIMEOUT 300)
target_compile_definitions(components_marker_components_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The component API: params bound to config fields, typed port handles.
ptg_test(components_api_test SOURCES component_api_test.cpp DEPS ptg_component_api
         LABELS "components;sanitize")
# Every example graph's components built through their factories with the graph's params.
ptg_test(components_every_component_builds_test SOURCES every_component_builds_test.cpp
         DEPS ptg_harness ptg_components LABELS "components" TIMEOUT 300)
target_compile_definitions(components_every_component_builds_test
                           PRIVATE PTG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
