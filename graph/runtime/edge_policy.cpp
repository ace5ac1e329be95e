#include "graph/runtime/edge_policy.hpp"

namespace ptg::runtime {

EdgeQos qos_for(const std::string& message_type, const graph::Endpoint& binding) {
  auto qos = graph::default_qos(message_type);
  if (binding.reliable) qos.reliable = *binding.reliable;
  if (binding.depth) qos.depth = *binding.depth;
  if (binding.transient_local) qos.transient_local = *binding.transient_local;
  return qos;
}

dds::TopicQos to_dds(const EdgeQos& qos) {
  return {.reliable = qos.reliable, .depth = qos.depth, .transient_local = qos.transient_local};
}

}  // namespace ptg::runtime
