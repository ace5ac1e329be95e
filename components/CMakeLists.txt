# components/: the component API (contracts, registry) and every component family's adapters.

# What every file reader shares, below graph/ and the components' own file readers alike:
# diagnostics (file:line:column, key, message, hint; load_or_throw), and for the YAML readers
# where a node is (yaml-cpp in that header only).
ptg_library(ptg_files SOURCES files/diagnostics.cpp files/scalar_kind.cpp)
ptg_library(ptg_files_yaml SOURCES files/yaml_reading.cpp DEPS ptg_files ptg::dep::yaml)
ptg_library(ptg_component_api SOURCES api/contract.cpp api/registry.cpp api/component.cpp
  DEPS ptg_msgs ptg::dep::eigen)
# Shared algorithms (plain C++): global and greedy assignment (the tracker, pteval's metrics),
# CRC-32 (MCAP, the flow counter's event log), the probe check and test pattern.
ptg_library(ptg_util_core SOURCES util/core/probe_check.cpp util/core/test_pattern.cpp
                                  util/core/assignment.cpp util/core/crc32.cpp)
# MCAP files (recorder and player): writer, reader. Plain C++.
ptg_library(ptg_record_core SOURCES record/core/mcap_codec.cpp record/core/mcap_writer.cpp
  record/core/mcap_scanner.cpp record/core/mcap_reader.cpp DEPS ptg_util_core)

# Real data as streams. The core (file sequences and their times) is plain C++; the readers of
# PCD and image files (PCL and OpenCV inside) and the OpenNI2 camera make messages.
ptg_library(ptg_source_core SOURCES source/core/file_sequence.cpp)
ptg_library(ptg_source_io SOURCES source/readers.cpp source/openni2_camera.cpp
  DEPS ptg_msgs ptg_source_core
  PRIVATE_DEPS ptg_msgs_pcl ptg_msgs_cv ptg::dep::pcl ptg::dep::opencv ptg::dep::openni2)

# The simulator: scenarios, motion, ray casting, device models. Plain C++.
ptg_library(ptg_sim_core
  SOURCES sim/core/scenario.cpp sim/core/motion.cpp sim/core/render.cpp sim/core/sensors.cpp
          sim/core/camera_sim.cpp sim/core/preview.cpp sim/core/truth.cpp
  DEPS ptg::dep::eigen
  PRIVATE_DEPS ptg::dep::apriltag ptg::dep::opencv)
# Scenario files (YAML, line:column diagnostics) into the core's Scenario.
ptg_library(ptg_sim_scenario SOURCES sim/scenario_file.cpp
  DEPS ptg_sim_core ptg_files PRIVATE_DEPS ptg_files_yaml)

# The people tracker: assignment, constant-velocity Kalman filter, multi-camera fusion
# in stamp order, EM estimation of its noise. Plain C++.
ptg_library(ptg_tracker_core
  SOURCES tracker/core/kalman.cpp tracker/core/tracker.cpp tracker/core/em.cpp
  DEPS ptg_util_core ptg::dep::eigen)

# The people-flow counter (seed 003 section 2.4.4): zones, trajectories, the event log
# that keeps totals across restarts. Plain C++.
ptg_library(ptg_counter_core
  SOURCES counter/core/zones.cpp counter/core/flow_counter.cpp counter/core/event_log.cpp
  DEPS ptg_util_core)
# Zones files (YAML, line:column diagnostics) into the core's Zones.
ptg_library(ptg_counter_zones SOURCES counter/zones_file.cpp
  DEPS ptg_counter_core ptg_files PRIVATE_DEPS ptg_files_yaml)

# pteval's metrics: CLEAR MOT, IDF1, HOTA, flow counts, masks, poses, tables, JSON,
# SVG plots. Plain C++; pairs objects with the tracker's own assignment.
ptg_library(ptg_eval_core
  SOURCES eval/core/align.cpp eval/core/clear_mot.cpp eval/core/detection_metrics.cpp eval/core/idf1.cpp eval/core/hota.cpp
          eval/core/detail.cpp eval/core/flow_metrics.cpp eval/core/mask_metrics.cpp
          eval/core/pose_metrics.cpp eval/core/json_writer.cpp eval/core/report.cpp
          eval/core/plots.cpp
  DEPS ptg_util_core ptg::dep::eigen)
# Catalog messages into pteval's types.
ptg_library(ptg_eval_msgs SOURCES eval/convert.cpp DEPS ptg_eval_core ptg_counter_core ptg_msgs)

# Point-cloud geometry shared by the detectors, the user fusion and the ToF propagator: voxel
# grid, k-d tree, statistical outlier removal. Plain C++.
ptg_library(ptg_geometry_core SOURCES util/core/voxel_grid.cpp util/core/kd_tree.cpp
            util/core/organised_outlier_removal.cpp
  DEPS ptg::dep::eigen)

# The people detectors: ground-based (seed 004), ground planes by RANSAC, top-view
# heads (seed 003), per-user segmentation (seed 001). Plain C++.
ptg_library(ptg_detector_core
  SOURCES detector/core/ground_based.cpp detector/core/ground_plane.cpp
          detector/core/topview_heads.cpp detector/core/user_segmentation.cpp
  DEPS ptg_geometry_core ptg::dep::eigen)
# Users of several cameras fused into one cloud per person (seed 001). Plain C++.
ptg_library(ptg_fusion_core SOURCES fusion/core/user_fusion.cpp
  DEPS ptg_geometry_core ptg::dep::eigen)
# PCL's HOG + SVM person classifier behind a plain header (PCL inside the .cpp only).
ptg_library(ptg_detector_hog SOURCES detector/hog_classifier.cpp
  DEPS ptg_detector_core PRIVATE_DEPS ptg::dep::pcl)

# Each family's adapters: the contracts and the components that run them, on the family's own
# libraries, the component API, util's shared algorithms and the message catalog.
function(ptg_adapters family)
  cmake_parse_arguments(ARG "" "" "MORE_SOURCES;HEADERS" ${ARGN})
  ptg_library(ptg_${family}_components
    SOURCES ${family}/${family}_components.cpp ${ARG_MORE_SOURCES} HEADERS ${ARG_HEADERS}
    DEPS ptg_component_api ptg_msgs ${ARG_UNPARSED_ARGUMENTS})
endfunction()
ptg_adapters(sim ptg_sim_core ptg_sim_scenario MORE_SOURCES sim/sim_truth_components.cpp)
ptg_adapters(detector ptg_detector_core ptg_detector_hog ptg_geometry_core
             MORE_SOURCES detector/ground_based_components.cpp
             HEADERS detector/adapter_support.hpp)
ptg_adapters(fusion ptg_fusion_core)
ptg_adapters(tof ptg_tof_core)
ptg_adapters(marker ptg_marker_core ptg_marker_fusion ptg_marker_model)
ptg_adapters(tracker ptg_tracker_core)
ptg_adapters(counter ptg_counter_core ptg_counter_zones)
ptg_adapters(safety)
ptg_adapters(util ptg_util_core)
ptg_adapters(record ptg_record_core)
ptg_adapters(source ptg_source_core ptg_source_io)
ptg_adapters(eval ptg_eval_core ptg_eval_msgs)

# Every family's adapters, for programs that run components: adapters are reached only through
# their static registrations, which a plain static link drops, so each is linked whole.
add_library(ptg_components INTERFACE)
foreach(family sim detector fusion tof marker tracker counter safety util record source eval)
  target_link_libraries(ptg_components
                        INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,ptg_${family}_components>")
endforeach()

# The ToF propagator's background model (seed 000 section 3.2): Zivkovic's adaptive GMM on depth,
# masked update, maintenance and detection split. Plain C++.
ptg_library(ptg_tof_background SOURCES tof/core/background_model.cpp)
# Optical flow between ToF amplitude images (TV-L1, DIS, Farneback; OpenCV inside the .cpp).
ptg_library(ptg_tof_flow SOURCES tof/core/amplitude_flow.cpp PRIVATE_DEPS ptg::dep::opencv)
# The ToF propagator (seed 000): ring buffer, splatting, ground-truth correspondences,
# refinement and outlier rejection. Plain C++ (the flow behind its own library).
ptg_library(ptg_tof_core SOURCES tof/core/propagator.cpp
  DEPS ptg_tof_flow ptg_tof_background ptg_geometry_core ptg::dep::eigen)

# marker.tag_detector's core (seed 004): AprilTag 36h11 through libapriltag, poses by
# OpenCV's IPPE_SQUARE, region-of-interest tracking. Plain header; both libraries inside the .cpp.
ptg_library(ptg_marker_core SOURCES marker/core/tag_detector.cpp
  DEPS ptg::dep::eigen PRIVATE_DEPS ptg::dep::apriltag ptg::dep::opencv)
# marker.fusion's core (seed 004): the cube model, the two Kalman levels, odometry
# refinement. Plain C++ and Eigen.
ptg_library(ptg_marker_fusion SOURCES marker/core/cube_model.cpp marker/core/cube_fusion.cpp
                                      marker/core/odometry_refinement.cpp
  DEPS ptg::dep::eigen)
# Cube model files (configs/markers/*.yaml) with line:column diagnostics.
ptg_library(ptg_marker_model SOURCES marker/cube_model_file.cpp
  DEPS ptg_marker_fusion ptg_files PRIVATE_DEPS ptg_files_yaml)
