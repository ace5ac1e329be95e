// How the runtime binds an edge (DESIGN section 4): its DDS topic name and its QoS.
#pragma once

#include <cstddef>
#include <string>

#include "graph/dds/participant.hpp"
#include "graph/model/message_kinds.hpp"
#include "graph/model/resolved_graph.hpp"
#include "graph/model/wire_names.hpp"

namespace ptg::runtime {

// The QoS of an edge: the message kind's default (graph::default_qos) with the binding's
// YAML overrides applied. A reader of a topic that `writers` components write (every camera's
// detections into one tracker) gets the default depth once per writer unless its binding sets
// one: cameras on one grid tick together, and one instant of all of them must fit its queue.
using EdgeQos = graph::EdgeQos;
EdgeQos qos_for(const std::string& message_type, const graph::Endpoint& binding,
                std::size_t writers = 1);
// The same as graph/dds takes it.
dds::TopicQos to_dds(const EdgeQos& qos);

// Names on the wire (graph/model/wire_names.hpp), where the runtime uses them.
using graph::dds_topic_name;
using graph::heartbeat_topic_name;
using graph::participant_user_data;
using graph::status_topic_name;

}  // namespace ptg::runtime
