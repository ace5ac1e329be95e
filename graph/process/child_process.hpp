// A child process started with posix_spawn and always reaped: killed on destruction if it still
// runs. Used by the self-check, by `ptgraph run --local` (one process per host) and by the
// multi-process tests, and by `ptgraph deploy`
// (ansible-playbook).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ptg::graph {

// The first NAME in PATH's folders that is an executable file; nullopt when none is.
std::optional<std::filesystem::path> find_on_path(const std::string& name);

class ChildProcess {
 public:
  struct Options {
    std::string executable;
    std::vector<std::string> args;                // without argv[0]
    std::optional<std::filesystem::path> output;  // stdout and stderr go here; else inherited
    std::vector<std::string> environment = {};    // NAME=VALUE set on top of this process's
  };

  // Throws std::system_error naming the executable when it cannot be started.
  explicit ChildProcess(const Options& options);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;

  pid_t pid() const { return pid_; }

  // The exit status (128 + signal number when killed by a signal), or nullopt when it still runs
  // after `timeout`.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);

  // SIGTERM, for a clean stop; wait_for() tells when it is done.
  void terminate() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace ptg::graph
