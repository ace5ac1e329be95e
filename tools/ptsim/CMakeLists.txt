# command_line.cpp (the option tables and the manual) is compiled into tests/tools too, which read
# what each command declares.
ptg_executable(ptsim SOURCES main.cpp command_line.cpp
               DEPS ptg_cli ptg_sim_scenario ptg_record_core ptg_msgs
                    ptg::dep::opencv)
