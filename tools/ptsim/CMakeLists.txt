ptg_executable(ptsim SOURCES main.cpp DEPS ptg_sim_core ptg::dep::opencv)
