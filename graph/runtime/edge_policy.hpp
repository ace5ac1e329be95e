// How the runtime binds an edge (DESIGN section 4, issue 4): its DDS topic name and its QoS,
// from the message kind, before YAML overrides.
#pragma once

#include <cstdint>
#include <string>

namespace ptg::runtime {

struct EdgeQos {
  bool reliable = true;
  std::int32_t depth = 10;  // KEEP_LAST history of writers and readers
  bool transient_local = false;
};

// Sensor streams (images, depth, clouds, ToF frames and their plain variants): best effort,
// depth 2, a late frame is worthless. Calibration (CameraInfo) and transforms: reliable and
// transient local, so that a component started later still gets them. Heartbeats: best effort,
// depth 1. Everything else (detections, tracks, poses, flow, safety, status): reliable, depth 10.
EdgeQos default_qos(const std::string& message_type);

// The DDS topic of a graph topic: "ptg/GRAPH/TOPIC" for a topic that may cross hosts, and
// "ptg/GRAPH/HOST/TOPIC" for a host-local one (a forbidden type), so that two rigs on one
// network, or two hosts with a camera of the same name, never cross-talk.
std::string dds_topic_name(const std::string& graph, const std::string& topic,
                           const std::string& host_if_local = {});

}  // namespace ptg::runtime
