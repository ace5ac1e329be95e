# command_line.cpp (the option table and the manual) is compiled into tests/tools too, which read
# what ptfloor declares.
ptg_executable(ptfloor SOURCES main.cpp command_line.cpp
               DEPS ptg_cli ptg_detector_core ptg_source_io ptg_msgs ptg_graph)
