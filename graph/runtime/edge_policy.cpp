#include "graph/runtime/edge_policy.hpp"

#include <algorithm>

namespace ptg::runtime {

EdgeQos qos_for(const std::string& message_type, const graph::Endpoint& binding,
                std::size_t writers) {
  auto qos = graph::default_qos(message_type);
  if (binding.reliable) qos.reliable = *binding.reliable;
  qos.depth = binding.depth
                  ? *binding.depth
                  : qos.depth * static_cast<int>(std::clamp<std::size_t>(writers, 1, 1000));
  if (binding.transient_local) qos.transient_local = *binding.transient_local;
  return qos;
}

dds::TopicQos to_dds(const EdgeQos& qos) {
  return {.reliable = qos.reliable, .depth = qos.depth, .transient_local = qos.transient_local};
}

}  // namespace ptg::runtime
