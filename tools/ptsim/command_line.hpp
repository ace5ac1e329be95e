// ptsim's command line: each command's option table, with the command's prose, and the keys its
// code reads the parsed values with; the manual and the command pages are written from them.
#pragma once

#include <string>
#include <vector>

#include "tools/cli/options.hpp"

namespace ptg::ptsim {

struct CheckOptions {
  CheckOptions();
  cli::OptionTable table;
};

struct PreviewOptions {
  PreviewOptions();
  cli::OptionTable table;
  cli::PathOption out;
};

struct RenderOptions {
  RenderOptions();
  cli::OptionTable table;
  cli::TextOption camera;
  cli::NumberOption time;
  cli::TextOption what;
  cli::IntegerOption scale;
  cli::PathOption out;
};

struct CalibrationOptions {
  CalibrationOptions();
  cli::OptionTable table;
  cli::PathOption out;
};

struct ReportOptions {
  ReportOptions();
  cli::OptionTable table;
  cli::PathOption out;
};

// Every table of ptsim.
struct CommandLine {
  CheckOptions check;
  PreviewOptions preview;
  RenderOptions render;
  CalibrationOptions calibration;
  ReportOptions report;

  // The commands' tables in the manual's order.
  std::vector<const cli::OptionTable*> commands() const;
};

// `ptsim --help`.
std::string manual(const CommandLine& command_line);
// `ptsim COMMAND --help`.
std::string command_page(const cli::OptionTable& table);

}  // namespace ptg::ptsim
