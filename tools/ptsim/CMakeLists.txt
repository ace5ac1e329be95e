ptg_executable(ptsim SOURCES main.cpp DEPS ptg_sim_scenario ptg_record_core ptg_msgs ptg::dep::opencv)
