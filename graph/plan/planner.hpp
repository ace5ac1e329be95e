// Placement planning: which host runs what, how each topic travels, and what crosses the LAN,
// estimated from the components' traffic models. A forbidden type crossing hosts and a LAN over
// its budget are errors, reported before anything starts.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "graph/model/diagnostics.hpp"
#include "graph/model/resolved_graph.hpp"

namespace ptg::graph {

// How a topic's samples reach a reader. One process runs each host's components, so readers on
// the writer's host get the sample in process; readers elsewhere over the LAN.
enum class Transport { kInProcess, kLan };
const char* transport_name(Transport t);  // "in-process", "LAN"

struct TopicPlan {
  std::string topic;
  std::string type;
  std::vector<std::string> writer_hosts;
  std::vector<std::string> reader_hosts;
  Transport transport = Transport::kInProcess;  // kLan when any reader is on another host
  double bytes_per_message = 0;                 // largest among the writers
  double messages_per_second = 0;               // all writers together
  double mbit_per_second = 0;                   // produced, all writers together
  double lan_mbit_per_second = 0;               // sent over the LAN (one copy per remote host)
  bool forbidden_crossing = false;
  bool external = false;  // also read or written outside the graph
  std::map<std::string, double> mbit_per_second_by_writer;  // component name -> its share
};

struct HostPlan {
  std::string host;
  std::vector<std::string> components;
};

struct LinkPlan {
  std::string from;
  std::string to;
  double mbit_per_second = 0;
  std::vector<std::string> topics;
};

struct Plan {
  std::vector<HostPlan> hosts;
  std::vector<TopicPlan> topics;  // by name
  std::vector<LinkPlan> links;    // host pairs with LAN traffic, largest first
  double lan_mbit_per_second = 0;
  double budget_mbit_per_second = 0;
};

// Where the LAN budget comes from, for the over-budget error: lan.budget_mbps where a file
// gives it, else the graph's file (and the line of its name) where the default applies.
struct LanBudgetSource {
  bool given = false;
  SourceLocation where;
};

// The traffic of every output (each component's model, writers before readers, so a component
// that passes its input on carries the input's traffic), what crosses the LAN, and an error at
// the heaviest crossing reader when the LAN budget is exceeded.
Plan make_plan(const ResolvedGraph& graph, Diagnostics& diagnostics,
               const LanBudgetSource& budget = {});

// Where a host's DDS endpoint of a topic reaches: nowhere (in process only), the LAN, or only
// programs outside the graph on the same host (a forbidden type never leaves its host).
enum class DdsReach { kNone, kLan, kThisHost };

// What one host creates for a topic (`ptgraph run --host`), read off the plan: in-process
// delivery to its readers, a DDS reader for writers elsewhere, a DDS writer for readers
// elsewhere.
struct TopicBinding {
  std::string topic;
  std::string type;
  std::vector<Endpoint> writers;  // this host's
  std::vector<Endpoint> readers;  // this host's
  bool feeds_transforms = false;  // a frames.topics topic: the host's transform buffer reads it
  DdsReach dds_reader = DdsReach::kNone;
  DdsReach dds_writer = DdsReach::kNone;
  // A topic only this host reads (or nobody): its writers get a DDS writer anyway, which writes
  // only while a reader outside the graph matches it, so that every topic can be watched and
  // nothing is sent while nobody watches. On the LAN for a small type (a spy anywhere); on this
  // host only for a heavy one (`ptgraph spy snapshot` on this host).
  bool observable = false;
  std::vector<std::string> other_writer_hosts;
  std::vector<std::string> other_reader_hosts;  // frames.topics: every other host with components
};

// Every topic `host` writes, reads or follows for its transforms, in topic order.
std::vector<TopicBinding> host_bindings(const ResolvedGraph& graph, const Plan& plan,
                                        const std::string& host);

// The plan as an aligned text table (`ptgraph plan`) and as JSON (`ptgraph plan --json`).
std::string plan_table(const Plan& plan);
std::string plan_json(const Plan& plan);

}  // namespace ptg::graph
