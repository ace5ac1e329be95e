// pteval's command line: each command's option table, with the command's prose, and the keys
// its code reads the parsed values with; the manual and the command pages are written from them.
#pragma once

#include <string>
#include <vector>

#include "tools/cli/options.hpp"

namespace ptg::pteval {

struct TracksOptions {
  TracksOptions();
  cli::OptionTable table;
  cli::TextOption truth;
  cli::TextOption tracks;
  cli::TextOption states;
  cli::NumberOption thresholds;
  cli::PathOption json;
  cli::PathOption svg;
  cli::NumberOption min_mota;
  cli::NumberOption min_idf1;
  cli::TextOption exclude;
};

struct FlowOptions {
  FlowOptions();
  cli::OptionTable table;
  cli::PathOption zones;
  cli::TextOption truth;
  cli::TextOption events;
  cli::NumberOption tolerance;
  cli::PathOption json;
  cli::NumberOption min_accuracy;
};

struct DetectionsOptions {
  DetectionsOptions();
  cli::OptionTable table;
  cli::TextOption truth;
  cli::TextOption detections;
  cli::NumberOption threshold;
  cli::PathOption json;
  cli::PathOption scenario;
  cli::NumberOption max_range;
  cli::TextOption seen_at;
};

struct MasksOptions {
  MasksOptions();
  cli::OptionTable table;
  cli::TextOption truth;
  cli::TextOption estimate;
  cli::PathOption truth_file;
  cli::PathOption json;
};

struct PosesOptions {
  PosesOptions();
  cli::OptionTable table;
  cli::TextOption estimate;
  cli::TextOption truth;
  cli::NumberOption max_gap;
  cli::TextOption frame;
  cli::PathOption scenario;
  cli::NumberOption cube_height;
  cli::TextOption tags;
  cli::NumberOption stamp_tolerance;
  cli::NumberOption max_position_rmse;
  cli::NumberOption max_orientation_rmse;
  cli::PathOption json;
};

// `pteval em`: the tracker's noise by expectation-maximisation.
struct EmOptions {
  EmOptions();
  cli::OptionTable table;
  cli::TextOption truth;
  cli::TextOption detections;
  cli::NumberOption radius;
  cli::IntegerOption iterations;
};

struct SweepOptions {
  SweepOptions();
  cli::OptionTable table;
  cli::PathOption out;
  cli::NumberOption threshold;
  cli::TextOption states;
  cli::TextOption truth;
  cli::TextOption tracks;
};

struct TofOptions {
  TofOptions();
  cli::OptionTable table;
  cli::TextOption camera;
  cli::TextOption delays;
  cli::NumberOption delay;
  cli::TextOption truth_camera;
  cli::TextOption flow;
  cli::NumberOption duration;
  cli::NumberOption start;
  cli::NumberOption ground_truth_hz;
  cli::PathOption json;
  cli::PathOption svg;
  cli::NumberOption min_precision;
  cli::NumberOption min_recall;
};

// Every table of pteval.
struct CommandLine {
  TracksOptions tracks;
  FlowOptions flow;
  DetectionsOptions detections;
  MasksOptions masks;
  PosesOptions poses;
  EmOptions em;
  SweepOptions sweep;
  TofOptions tof;

  // The commands' tables in the manual's order.
  std::vector<const cli::OptionTable*> commands() const;
};

// `pteval --help`.
std::string manual(const CommandLine& command_line);
// `pteval COMMAND --help`.
std::string command_page(const cli::OptionTable& table);

}  // namespace ptg::pteval
