ptg_executable(pteval SOURCES main.cpp common.cpp tracks.cpp poses.cpp tof.cpp
  DEPS ptg_eval_msgs ptg_counter_zones ptg_record_core ptg_tracker_core ptg_msgs ptg_sim_scenario
  ptg_tof_replay)
