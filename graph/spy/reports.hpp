// What the spy's commands print, computed from a RigView (and the graph file when given): rows
// for `spy hosts`, `spy topics`, `spy hz`, `spy bw` and the findings of `spy check`, each as a
// table for people or JSON lines for programs. Plain functions of their inputs: no DDS, no clock.
// reports.cpp: hosts, topics, hz, echo; bandwidth.cpp: bw and its wire model; check.cpp;
// top.cpp; report_text.hpp: what they share.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "graph/model/clock_limit.hpp"
#include "graph/model/resolved_graph.hpp"
#include "graph/plan/planner.hpp"
#include "graph/spy/rig_view.hpp"

namespace ptg::spy {

struct SpyContext {
  const RigView* view = nullptr;
  const graph::ResolvedGraph* graph = nullptr;  // the graph file, when one was given
  const graph::Plan* plan = nullptr;            // its plan
  std::int64_t now_ns = 0;                      // wall clock
  double max_clock_offset_ms = graph::kDefaultMaxClockOffsetMs;
  bool allow_mixed = false;  // hosts on other versions or graph files are fine (a rollout)
  // The graph host the spy shares a machine with, when known: the status and heartbeats every
  // other host sends to the spy itself count on the links to it.
  std::string spy_host;
  // Message types that never cross the LAN: the graph's lan.forbid, else kDefaultHeavyTypes.
  std::set<std::string> heavy_types() const;
};

// Without a graph: the types ptgraph never sends over the LAN by default.
inline const std::set<std::string> kDefaultHeavyTypes = {
    "Image", "DepthImage", "PointCloud", "ToFFrame", "ImageRgb8FullHd", "ImageMono8FullHd"};

// ---- spy hosts
struct HostRow {
  std::string host;  // the ptgraph host, "" for another program's participant
  std::string graph;
  std::string role;  // host, local, status, spy; "" for another program
  std::string machine;
  std::string process;
  std::uint32_t pid = 0;
  std::string vendor;
  std::string version;
  std::string graph_hash;
  bool differs = false;  // version or graph hash unlike most hosts of its graph
  std::optional<double> clock_offset_ms;
  std::optional<double> clock_jitter_ms;
  bool clock_over_limit = false;
  std::optional<double> heard_s_ago;  // last heartbeat or status
  std::string state;                  // up, joining, lost since HH:MM:SS, returned HH:MM:SS, ...
  bool up = false;
  std::string guid;
};
std::vector<HostRow> host_rows(const SpyContext& context);
std::string format_hosts(const std::vector<HostRow>& rows, bool json);

// ---- spy topics
struct EndpointRow {
  std::string host;  // ptgraph host, else the machine, else "?"
  std::string process;
  std::string component;  // from the host's status: the component whose port uses the topic
  std::string qos;
  bool foreign = false;
};
struct TopicRow {
  std::string dds_topic;
  std::string type;
  std::string graph_topic;  // "detections/kinect1" for "ptg/GRAPH/detections/kinect1"
  bool ptgraph = false;     // a graph's or the runtime's topic
  std::vector<EndpointRow> writers;
  std::vector<EndpointRow> readers;
  std::vector<std::string> problems;  // readers matching no writer (and why), writers unread
  // A ptgraph writer with no reader: the runtime keeps one for observers on every small topic
  // and sends nothing until a reader matches.
  std::vector<std::string> notes;
};
std::vector<TopicRow> topic_rows(const SpyContext& context);
std::string format_topics(const std::vector<TopicRow>& rows, bool json);

// ---- spy hz: one row per port using the topic, writers first
struct RateRow {
  std::string graph_topic;
  std::string host;
  std::string component;
  std::string port;
  bool writer = true;
  double messages_per_s = 0;
  double bytes_per_s = 0;
  double interval_min_ms = 0;
  double interval_max_ms = 0;
  double interval_jitter_ms = 0;
  std::uint64_t drops = 0;
  double latency_p50_ms = 0;
  std::optional<double> plan_messages_per_s;  // the plan's estimate for the topic
  bool over_estimate = false;                 // 50% above the plan's estimate
};
// `topic`: a graph topic name or its DDS name; empty: every topic.
std::vector<RateRow> rate_rows(const SpyContext& context, const std::string& topic);
std::string format_rates(const std::vector<RateRow>& rows, bool json);

// ---- spy bw: per host pair over the LAN, measured at the writer
struct LinkRow {
  std::string from;
  std::string to;
  double payload_mbps = 0;  // what the writers on `from` sent to readers on `to`
  double wire_mbps = 0;     // with RTPS, UDP, IP and Ethernet headers and reliability traffic
  std::optional<double> received_mbps;  // what the readers on `to` got (inputs' figures)
  std::optional<double> plan_mbps;
  std::vector<std::string> topics;
  bool over_estimate = false;  // 50% above the plan
};
// What a host's components write, wherever it goes (in process, shared memory, LAN), apart
// from the LAN share of it.
struct HostTraffic {
  std::string host;
  double written_mbps = 0;      // every output port
  double lan_payload_mbps = 0;  // of that, sent to other hosts (each reader host counted)
  std::string heaviest_topic;   // the output topic with the most bytes
  double heaviest_mbps = 0;
};
struct Bandwidth {
  std::int64_t time_ns = 0;  // when (the spy's wall clock)
  std::vector<LinkRow> links;
  std::vector<HostTraffic> hosts;
  double lan_wire_mbps = 0;
  std::optional<double> budget_mbps;
  bool over_budget = false;
};
Bandwidth bandwidth(const SpyContext& context);
std::string format_bandwidth(const Bandwidth& bw, bool json);

// ---- spy check
struct Finding {
  enum class Severity { kNote, kDegraded, kBroken };  // a note leaves the rig healthy
  Severity severity = Severity::kDegraded;
  std::string subject;  // host, component or topic
  std::string what;
};
std::vector<Finding> check_rig(const SpyContext& context);
// The table ends with the verdict line; JSON: one object per finding, then
// {"verdict": "healthy"|"degraded"|"broken", "status": 0|3|4, "findings": N, "time_ns": T}.
std::string format_findings(const std::vector<Finding>& findings, bool json, std::int64_t now_ns);
// 0 healthy, 3 degraded, 4 broken.
int check_exit_status(const std::vector<Finding>& findings);

// ---- spy top: one row per component of every host, htop-like
struct TopRow {
  std::string host;
  std::string component;
  std::string type;
  std::string state;                  // running, starting, failed, stopped; "lost" when its host is
  std::optional<double> cpu_percent;  // of one core, between the host's last two statuses
  double in_per_s = 0;                // messages in and out, all ports
  double out_per_s = 0;
  std::uint64_t drops = 0;
  double latency_p50_ms = 0;  // the worst input's
  double latency_p99_ms = 0;
  std::uint32_t restarts = 0;
};
enum class TopSort { kHost, kCpu, kRate, kLatency, kDrops };
const char* top_sort_name(TopSort sort);
// Remembers each component's CPU time so that the next call gives its CPU share.
class TopModel {
 public:
  // Rows of every host (or only `host_filter`'s), sorted, busiest first except by host.
  std::vector<TopRow> rows(const SpyContext& context, TopSort sort, const std::string& host_filter);

 private:
  struct Seen {
    double cpu_time_s = 0;
    std::int64_t status_ns = 0;  // the status's header stamp
    std::optional<double> percent;
  };
  std::map<std::pair<std::string, std::string>, Seen> seen_;
};
// The screen: hosts with their clock offsets and state, LAN use against the budget, the rows.
std::string format_top(const SpyContext& context, const std::vector<TopRow>& rows,
                       const Bandwidth& bw, TopSort sort, const std::string& host_filter);

// ---- spy echo: which DDS topic a name means, and whether the spy may subscribe to it here
struct EchoTarget {
  std::string dds_topic;
  std::string type;                       // DDS type name ("ptg::msg::Detections")
  QosSummary qos;                         // what its writers offer (the reader asks no more)
  bool heavy = false;                     // a heavy type: never subscribed across the LAN
  std::vector<std::string> writer_hosts;  // where its writers run (ptgraph host or machine)
  std::string refusal;                    // why not here; empty: subscribe
  std::string metadata;  // for a refused heavy topic: rate, size, latency from the status
};
// `machine`: this machine's host name; nullopt with `error` for a name nobody uses.
std::optional<EchoTarget> echo_target(const SpyContext& context, const std::string& topic,
                                      const std::string& machine, std::string& error);

// A number with `digits` decimals ("12.3").
std::string format_number(double value, int digits);

// "12:03:04" (UTC) of a wall-clock time.
std::string clock_time(std::int64_t wall_ns);

}  // namespace ptg::spy
