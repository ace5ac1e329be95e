// A graph after validation: every component with its contract and typed params, every topic
// with its type, writers and readers.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "components/api/contract.hpp"
#include "graph/model/graph_document.hpp"

namespace ptg::graph {

struct ResolvedComponent {
  std::string name;
  SourceLocation where;
  std::string type;
  std::string host;  // "" when the graph did not say (an error was reported)
  const component::Contract* contract = nullptr;  // from the registry; outlives this graph
  component::Params params;
  std::string restart = "never";
};

struct Endpoint {
  std::size_t component = 0;  // index into ResolvedGraph::components
  std::string port;
  SourceLocation where;  // of the topic name in the file
  bool feedback = false;
  std::optional<bool> reliable;  // QoS overrides from the binding
  std::optional<int> depth;
  std::optional<bool> transient_local;
};

struct Topic {
  std::string name;
  std::string type;  // message type short name; "" when no contract gave one
  std::vector<Endpoint> writers;
  std::vector<Endpoint> readers;
  bool external = false;  // some binding said programs outside the graph use it
};

struct ResolvedGraph {
  std::string name;
  long domain = 0;
  std::vector<std::string> hosts;
  double lan_budget_mbps = 100;
  std::set<std::string> forbidden_types;
  std::vector<ResolvedComponent> components;
  std::map<std::string, Topic> topics;
};

}  // namespace ptg::graph
