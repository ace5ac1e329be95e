// What the commands that reach a running rig share (run, status, spy): the graph checked as
// validate checks it, the DDS interfaces and peers from the command line and the inventory,
// and SIGINT/SIGTERM taken without a handler.
#pragma once

#include <pthread.h>

#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graph/check.hpp"
#include "tools/cli/options.hpp"
#include "tools/ptgraph/command_line.hpp"

namespace ptg::tools {

// SIGINT and SIGTERM are blocked in every thread and taken synchronously with sigtimedwait, so
// that no handler and no global flag is needed. Must run before any thread is started.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  }
  ~StopSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal that arrived within `timeout`, or 0.
  int wait(std::chrono::milliseconds timeout) const {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
    ts.tv_nsec = static_cast<long>((timeout.count() % 1000) * 1'000'000);
    const int s = sigtimedwait(&set_, nullptr, &ts);
    return s > 0 ? s : 0;
  }

 private:
  sigset_t set_{};
  sigset_t previous_{};
};

// This ptgraph binary (/proc/self/exe), to start it again as another process: `fallback` when
// the link cannot be read.
std::string self_executable(const std::string& fallback = "ptgraph");

// --inventory: this host's address as the DDS interface, the other hosts' as unicast peers
// (`self` empty: an observer, every host a peer). False, with the errors printed, when the
// inventory is invalid or lacks a host of the graph.
bool apply_inventory(const std::filesystem::path& file, const graph::ResolvedGraph& g,
                     const std::string& self, std::vector<std::string>& interfaces,
                     std::vector<std::string>& peers);

// --loopback, then every --interface and --peer given, in their order.
void network_of(const NetworkOptions& options, const cli::ParsedArgs& args,
                std::vector<std::string>& interfaces, std::vector<std::string>& peers);

// The graph of FILE, checked; nullopt (diagnostics printed, `status` set) when it is invalid.
std::optional<graph::CheckedGraph> checked_graph(const std::filesystem::path& file,
                                                 const char* command, int& status);

}  // namespace ptg::tools
