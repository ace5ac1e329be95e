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

Plan make_plan(const ResolvedGraph& graph, Diagnostics& diagnostics,
               const SourceLocation& budget_where = {});

// The plan as an aligned text table (`ptgraph plan`) and as JSON (`ptgraph plan --json`).
std::string plan_table(const Plan& plan);
std::string plan_json(const Plan& plan);

}  // namespace ptg::graph
