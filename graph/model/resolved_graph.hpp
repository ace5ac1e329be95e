// A graph after validation: every component with its contract and typed params, every topic
// with its type, writers and readers.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "components/api/contract.hpp"
#include "graph/model/clock_limit.hpp"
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
  bool drop_newest = false;  // inputs only
};

struct Topic {
  std::string name;
  std::string type;  // message type short name; "" when no contract gave one
  std::vector<Endpoint> writers;
  std::vector<Endpoint> readers;
  bool external = false;  // some binding said programs outside the graph use it
};

// A static transform from a calibration file: parent_T_child, points of `child` into `parent`.
struct StaticTransform {
  std::string parent;
  std::string child;
  std::array<double, 3> translation{};         // m
  std::array<double, 4> rotation{0, 0, 0, 1};  // unit quaternion x, y, z, w
  SourceLocation where;
};

// A camera's floor from a calibration file's ground_planes (written by ptfloor --calibration):
// a x + b y + c z + d = 0 in the camera's frame, (a, b, c) a unit normal towards the camera, so d
// is the camera's height above its floor.
struct StoredGroundPlane {
  std::string frame;
  std::array<double, 4> plane{0, 0, -1, 0};
  SourceLocation where;
};

struct ResolvedGraph {
  std::string name;
  long domain = 0;
  std::vector<std::string> hosts;
  double lan_budget_mbps = 100;
  // Hosts whose clocks differ from the master's by more than this are warned about (run) and
  // refused (preflight).
  double max_clock_offset_ms = kDefaultMaxClockOffsetMs;
  std::set<std::string> forbidden_types;
  std::vector<ResolvedComponent> components;
  std::map<std::string, Topic> topics;
  std::vector<StaticTransform> static_transforms;  // from frames.calibration
  std::vector<StoredGroundPlane> ground_planes;    // from frames.calibration
  std::vector<std::string> transform_topics;       // frames.topics: Transform or Transforms
};

}  // namespace ptg::graph
