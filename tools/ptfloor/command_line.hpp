// ptfloor's command line: its option table, with its prose, and the keys its code reads the
// parsed values with; the manual is written from them.
#pragma once

#include <string>

#include "tools/cli/options.hpp"

namespace ptg::ptfloor {

struct CommandLine {
  CommandLine();
  cli::OptionTable table;
  cli::TextOption up;
  cli::IntegerOption pick;
  cli::NumberOption inlier;
  cli::IntegerOption planes;
  cli::PathOption out;
  cli::PathOption calibration;
  cli::TextOption frame;
};

// `ptfloor --help`.
std::string manual(const CommandLine& command_line);

}  // namespace ptg::ptfloor
