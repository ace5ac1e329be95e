// One host of a running graph (`ptgraph run FILE --host NAME`): builds the components placed on
// the host, binds every port to its topic with the transport the plan gives it (in process for
// readers here, Fast DDS for readers on other hosts, a host-local DDS topic for heavy types
// that programs outside the graph read), runs them on strands over a thread pool, drives their
// timers, publishes a 1 Hz HostStatus and heartbeats, watches the other hosts, and isolates and
// restarts components that fail.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "graph/dds/participant.hpp"
#include "graph/model/resolved_graph.hpp"
#include "graph/plan/planner.hpp"
#include "graph/runtime/clock.hpp"
#include "graph/runtime/status_table.hpp"

namespace ptg::runtime {

struct HostOptions {
  std::string host;
  GraphClock clock;
  // Interfaces and discovery peers of the LAN participant; its domain comes from the graph.
  dds::ParticipantConfig participant;
  std::chrono::milliseconds status_period{1000};
  std::chrono::milliseconds heartbeat_period{250};
  std::chrono::milliseconds lost_after{1500};      // lost within 2 s, with the 100 ms poll
  std::size_t threads = 0;                         // 0: one per core
  std::chrono::milliseconds restart_backoff{500};  // doubles per restart
  std::chrono::milliseconds restart_backoff_max{30000};
  // This host's wall clock as the heartbeat exchange reads it (clock offsets are measured
  // with it); a test shifts it to play a host whose clock is off.
  std::function<std::int64_t()> wall_clock = wall_now_ns;
  // Where log lines go (one line each, without newline); default: stderr.
  std::function<void(const std::string&)> log;
  // Before anything is built the host listens to the graph's heartbeats, until it hears the
  // master (the master: any other host), at most this long (the first host up waits it all).
  // A process already running this host refuses this one: RuntimeError naming it (pid,
  // machine, since when). The run's clock of the hosts already up (the master's first) must
  // match this one's kind and speed, and with adopt_origin its origin becomes this host's, so
  // that a host started or restarted late joins the scenario where it is. 0: no listening.
  std::chrono::milliseconds join_window{3000};
  // The clock's origin is only this process's start (`ptgraph run --host` without
  // --clock-origin): take the run's from the hosts already up when one is heard.
  bool adopt_origin = false;
  // What this process runs, reported in its status and its participant's discovery data so
  // that a spy flags hosts that differ: ptgraph's version and graph::graph_files_hash.
  std::string version;
  std::string graph_hash;
};

class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class HostRuntime {
 public:
  // Joins the graph's hosts (HostOptions::join_window), then builds and binds everything;
  // throws RuntimeError naming the component, port or topic that cannot run (an unknown host, a
  // contract-only type, a forbidden type that would cross hosts), or the process that already
  // runs this host.
  HostRuntime(const graph::ResolvedGraph& graph, HostOptions options);
  // With the graph's plan (graph::check_graph_file gives it): each topic is bound as the plan's
  // host_bindings say. The constructor above plans the graph itself.
  HostRuntime(const graph::ResolvedGraph& graph, graph::Plan plan, HostOptions options);
  ~HostRuntime();  // stops
  HostRuntime(const HostRuntime&) = delete;
  HostRuntime& operator=(const HostRuntime&) = delete;

  // Starts the components, then their timers and the health reports.
  void start();
  // Stops timers and inputs, lets queued messages finish (at most about 1 s), calls every
  // component's stop() so that sinks flush, and closes DDS. Idempotent.
  void stop();

  const std::string& host() const;
  // The graph's master: its first host. Clock offsets are measured against it.
  const std::string& master() const;
  // This host's status now (the 1 Hz report).
  msg::HostStatus status();
  // The last status of every host heard from, this one included.
  std::vector<HostSnapshot> hosts() const;
  // Set once another process runs this host too and this one is the younger: why it should
  // stop (`ptgraph run` then stops, exit 3). The older one goes on.
  std::optional<std::string> displaced() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The first line of a log message: "12:00:01.234 HOST: TEXT".
std::string log_line(std::string_view host, std::string_view text);

}  // namespace ptg::runtime
