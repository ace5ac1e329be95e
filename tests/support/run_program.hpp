// Runs one of the project's programs as a user would, and hands back its exit status and what it
// printed (stdout and stderr together).
#pragma once

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "graph/process/child_process.hpp"
#include "tests/support/files.hpp"

namespace ptg::testing {

struct ProgramRun {
  int status = -1;  // -1: still running after `timeout` (then killed)
  std::string output;
};

inline ProgramRun run_program(const std::string& executable, std::vector<std::string> args,
                              std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto log =
      std::filesystem::temp_directory_path() / ("ptg_program_" + std::to_string(getpid()) + ".log");
  graph::ChildProcess p({.executable = executable, .args = std::move(args), .output = log});
  ProgramRun r;
  r.status = p.wait_for(timeout).value_or(-1);
  r.output = read_text(log);
  std::filesystem::remove(log);
  return r;
}

}  // namespace ptg::testing
