// How the runtime binds an edge (DESIGN section 4): its DDS topic name and its QoS.
#pragma once

#include <string>

#include "graph/dds/participant.hpp"
#include "graph/model/message_kinds.hpp"
#include "graph/model/resolved_graph.hpp"

namespace ptg::runtime {

// The QoS of an edge: the message kind's default (graph::default_qos) with the binding's
// YAML overrides applied.
using EdgeQos = graph::EdgeQos;
EdgeQos qos_for(const std::string& message_type, const graph::Endpoint& binding);
// The same as graph/dds takes it.
dds::TopicQos to_dds(const EdgeQos& qos);

// The DDS topic of a graph topic: "ptg/GRAPH/TOPIC" for a topic that may cross hosts, and
// "ptg/GRAPH/HOST/TOPIC" for a host-local one (a forbidden type), so that two rigs on one
// network, or two hosts with a camera of the same name, never cross-talk.
std::string dds_topic_name(const std::string& graph, const std::string& topic,
                           const std::string& host_if_local = {});

// The runtime's own topics, apart from every graph topic ("ptg/..."): each host's 1 Hz
// HostStatus and its heartbeats.
std::string status_topic_name(const std::string& graph);     // "ptgraph/GRAPH/status"
std::string heartbeat_topic_name(const std::string& graph);  // "ptgraph/GRAPH/heartbeat"

}  // namespace ptg::runtime
