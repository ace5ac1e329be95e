// pteval: how good is it? Tracks against the truth (CLEAR MOT, IDF1, HOTA), flow counts against
// the real crossings, segmentation masks and poses against theirs, read from recordings; the EM
// estimate of the tracker's noise from recorded detections; the ToF propagator on a scenario.
// The commands live in tracks.cpp, poses.cpp and tof.cpp, their option tables and the manual in
// command_line.cpp; this file is the dispatch.
#include <iostream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/cli/options.hpp"
#include "tools/pteval/command_line.hpp"
#include "tools/pteval/common.hpp"

namespace {

using namespace ptg::pteval;  // NOLINT(google-build-using-namespace): the tool's own namespace

// Parses a command's arguments with its table: its page on --help, else the command's result.
template <class Options>
int dispatch(const Options& options, std::span<const std::string> args,
             int (*command)(const Options&, const ptg::cli::ParsedArgs&)) {
  const auto parsed = options.table.parse(args);
  if (parsed.help_requested()) {
    std::cout << command_page(options.table);
    return exit_status::kSuccess;
  }
  return command(options, parsed);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const CommandLine cli;
  std::vector<std::string> names;
  for (const auto* table : cli.commands()) names.push_back(table->info().command);
  if (args.empty()) {
    return usage("",
                 "expected a command: tracks, flow, detections, masks, poses, em, sweep or tof");
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << manual(cli);
    return exit_status::kSuccess;
  }
  const std::string& command = args[0];
  const std::span<const std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "tracks") return dispatch(cli.tracks, rest, tracks_command);
    if (command == "flow") return dispatch(cli.flow, rest, flow_command);
    if (command == "detections") return dispatch(cli.detections, rest, detections_command);
    if (command == "masks") return dispatch(cli.masks, rest, masks_command);
    if (command == "poses") return dispatch(cli.poses, rest, poses_command);
    if (command == "em") return dispatch(cli.em, rest, em_command);
    if (command == "sweep") return dispatch(cli.sweep, rest, sweep_command);
    if (command == "tof") return dispatch(cli.tof, rest, tof_command);
  } catch (const ptg::cli::UsageError& e) {
    std::cerr << "pteval: " << e.what() << "\nTry 'pteval " << command << " --help'.\n";
    return exit_status::kUsage;
  } catch (const std::exception& e) {
    // A recording, zones file or scenario that cannot be read or lacks what is needed.
    std::cerr << "pteval: " << e.what() << "\n";
    return exit_status::pteval::kUnusableInput;
  }
  const std::string near = ptg::cli::closest_name(command, names);
  return usage("", "unknown command '" + command + "'" +
                       (near.empty() ? "" : "; did you mean '" + near + "'?"));
}
