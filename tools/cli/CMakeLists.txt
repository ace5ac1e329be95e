# The command-line programs' shared pieces: option tables, manual pages, exit statuses.
ptg_library(ptg_cli SOURCES options.cpp text.cpp manual.cpp HEADERS exit_codes.hpp)
