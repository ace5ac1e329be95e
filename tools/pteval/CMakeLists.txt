# The ToF propagator on a simulated scenario, offline, scored per pixel: what `pteval tof`
# runs, and the ToF accuracy test.
ptg_library(ptg_tof_replay SOURCES tof_replay.cpp
  DEPS ptg_tof_core ptg_sim_core ptg_eval_core ptg_geometry_core)

# command_line.cpp (the option tables and the manual) is compiled into tests/tools too, which read
# what each command declares.
ptg_executable(pteval SOURCES main.cpp command_line.cpp common.cpp tracks.cpp poses.cpp tof.cpp
  DEPS ptg_cli ptg_eval_msgs ptg_counter_zones ptg_record_core ptg_tracker_core
  ptg_msgs ptg_sim_scenario ptg_tof_replay)
