// `ptgraph preflight`: whether a rig can run a graph, checked on its machines before it starts.
// Facts come from each host (over ssh: its version and release, addresses, chrony's state, the
// disk where its components write) and from a probe graph run on every host at once: for each
// planned LAN edge (a topic from a writer host to a reader host) a util.probe_source on the
// writer sends messages of the edge's size, with its QoS, at a multiple of its planned rate for
// a few seconds, and a util.probe_sink on the reader counts them (loss, latency p99). The
// runtimes of that run measure each host's clock offset to the master as the graph's would.
// Everything here is data: the probe graph's text and the verdicts; no ssh, no DDS.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graph/deploy/deploy_plan.hpp"
#include "graph/model/message_kinds.hpp"
#include "graph/model/resolved_graph.hpp"
#include "graph/plan/planner.hpp"

namespace ptg::deploy {

// A planned LAN edge and its probe.
struct ProbeEdge {
  std::string topic;
  std::string type;
  std::string from;  // the writer's host
  std::string to;    // a reader's host
  double bytes_per_message = 0;
  double messages_per_second = 0;  // planned, the writers on `from` together
  graph::EdgeQos qos;
  std::string source;  // the probe graph's component names
  std::string sink;
};

// Every (topic, writer host, reader host) the plan sends over the LAN, in the plan's topic
// order; forbidden crossings are left out (validate refuses them).
std::vector<ProbeEdge> lan_edges(const graph::ResolvedGraph& graph, const graph::Plan& plan);

struct ProbeSettings {
  double rate_factor = 2;    // the probe's rate over the planned one
  double seconds = 2;        // how long each probe sends
  double start_after_s = 4;  // after its host starts: discovery of every host first
  std::string report_dir;    // where the sinks write SINK.yaml, on their hosts
  std::map<std::string, std::int64_t> payload_bytes;  // by source; 0 when absent
};

// The probe graph (YAML): GRAPH-preflight on the graph's domain and hosts.
std::string probe_graph_yaml(const graph::ResolvedGraph& graph, const std::vector<ProbeEdge>& edges,
                             const ProbeSettings& settings);

// What one host answered over ssh (preflight/HOST.json, written by the playbook).
struct HostFacts {
  std::string machine;  // its hostname
  std::vector<std::string> addresses;
  std::string version;  // the installed package's; "" when none
  std::string current;  // the current link's target; "" when none
  int chrony_rc = -1;   // of `chronyc -n tracking`
  std::vector<std::string> chrony;
  struct Disk {
    std::string dir;
    std::uintmax_t free_kb = 0;
  };
  std::vector<Disk> disks;  // where its components write
  int probe_rc = -1;        // the probe run's exit status; -1 when it did not run
  std::vector<std::string> probe_log;
  std::map<std::string, std::string> reports;  // sink name -> its YAML report
};

// Reads preflight/HOST.json; nullopt when the file is missing (the host did not answer).
std::optional<HostFacts> read_host_facts(const std::filesystem::path& file, std::string& error);

struct PreflightLimits {
  double max_clock_offset_ms = graph::kDefaultMaxClockOffsetMs;
  double max_latency_ms = 100;
  std::uintmax_t min_free_mb = 1024;
  double min_delivered = 0.99;  // of the probe's messages (best-effort edges; reliable: all)
};

struct PreflightRow {
  std::string check;    // ssh, version, address, unique, clock, disk, discovery, link
  std::string subject;  // a host, "A -> B", or a topic with its hosts
  bool ok = false;
  std::string detail;
};

// One row per check: hosts as `facts` has them (nullopt: no answer), the clock offsets the
// probe run's runtimes measured (host -> ms; absent: not heard), the edges and their probes.
std::vector<PreflightRow> evaluate_preflight(
    const DeployPlan& plan, const std::map<std::string, std::optional<HostFacts>>& facts,
    const std::map<std::string, double>& clock_offsets_ms, const std::vector<ProbeEdge>& edges,
    const ProbeSettings& settings, const PreflightLimits& limits);

// The table (or one JSON object a row) and a last line with the verdict.
std::string format_preflight(const std::vector<PreflightRow>& rows, bool json);

}  // namespace ptg::deploy
