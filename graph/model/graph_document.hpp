// A graph file as written, after includes and replication, before any check against the
// component registry. Every value keeps where it came from.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "components/files/scalar_kind.hpp"
#include "graph/model/diagnostics.hpp"

namespace ptg::graph {

template <class T>
struct Located {
  T value{};
  SourceLocation where;
};

// A param as the YAML scalar it was written as; typed by the validator against the contract.
struct ParamLiteral {
  std::string name;
  SourceLocation name_where;
  std::string text;
  SourceLocation where;
  // "30" is a string, 30 an integer, `true` a boolean; a missing value is null. A value quoted
  // only for YAML's sake in a replicate block ("{i}") is typed as written plain.
  files::ScalarKind kind = files::ScalarKind::kString;
  bool is_scalar = true;  // false for a sequence or mapping, which no param accepts
};

// An input or output bound to a topic: `cloud: kinect1/points`, or as a mapping
// `tracks: { topic: tracks, feedback: true }` (an input closing a deliberate cycle) or
// `tracks: { topic: tracks, external: true }` (read or written by programs outside the graph:
// a robot controller, a UI, the spy), which silences the unread/unwritten warnings.
//
// QoS overrides of the message kind's defaults, also in the mapping form:
// `{ topic: T, reliable: false, depth: 2, transient_local: true }`; for an input `depth` is its
// queue (drop-oldest), for an output the writer's history.
struct PortBinding {
  std::string port;
  SourceLocation port_where;
  std::string topic;
  SourceLocation topic_where;
  bool feedback = false;
  bool external = false;
  std::optional<bool> reliable;
  std::optional<int> depth;
  std::optional<bool> transient_local;
  bool drop_newest =
      false;  // inputs: a full queue refuses the new message (default: drops the oldest)
};

struct ComponentDecl {
  std::string name;
  SourceLocation where;  // of the name
  Located<std::string> type;
  std::optional<Located<std::string>> host;
  std::vector<ParamLiteral> params;
  std::vector<PortBinding> inputs;
  std::vector<PortBinding> outputs;
  std::optional<Located<std::string>> restart;  // never | on-failure
  // Ports whose binding the loader refused (a bad topic name, reported): not "unconnected".
  std::vector<std::string> refused_ports;
  std::optional<int> replica;  // i of a replicate: block
};

struct GraphDocument {
  std::optional<Located<std::string>> name;
  Located<long> domain{0, {}};
  std::vector<Located<std::string>> hosts;
  std::optional<Located<double>> lan_budget_mbps;
  std::optional<Located<double>> lan_max_clock_offset_ms;
  std::optional<std::vector<Located<std::string>>> lan_forbid;  // nullopt: the default list
  std::vector<ComponentDecl> components;
  // frames: calibration files (paths relative to the graph file, resolved here) and the
  // Transform topics every host's transform buffer follows.
  std::vector<Located<std::string>> calibration_files;
  std::vector<Located<std::string>> transform_topics;
  std::vector<std::string> files;  // the top file first, then every included file
  bool parsed_all = true;          // false: a file could not be read or parsed (reported)
};

}  // namespace ptg::graph
