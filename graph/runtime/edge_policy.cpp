#include "graph/runtime/edge_policy.hpp"

#include <algorithm>

#include "graph/model/message_kinds.hpp"

namespace ptg::runtime {

EdgeQos default_qos(const std::string& type) {
  const auto& heavy = graph::default_forbidden_types();
  if (std::find(heavy.begin(), heavy.end(), type) != heavy.end()) {
    return {.reliable = false, .depth = 2, .transient_local = false};
  }
  if (type == "CameraInfo") return {.reliable = true, .depth = 1, .transient_local = true};
  if (type == "Transform" || type == "Transforms") {
    return {.reliable = true, .depth = 100, .transient_local = true};
  }
  if (type == "Heartbeat") return {.reliable = false, .depth = 1, .transient_local = false};
  return {.reliable = true, .depth = 10, .transient_local = false};
}

std::string dds_topic_name(const std::string& graph, const std::string& topic,
                           const std::string& host_if_local) {
  std::string name = "ptg/" + graph + "/";
  if (!host_if_local.empty()) name += host_if_local + "/";
  return name + topic;
}

}  // namespace ptg::runtime
