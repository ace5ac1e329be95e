#include "graph/runtime/status_monitor.hpp"

#include "graph/model/message_kinds.hpp"
#include "graph/runtime/clock.hpp"
#include "graph/runtime/edge_policy.hpp"

namespace ptg::runtime {

dds::TopicQos status_qos() {
  return {.reliable = true, .depth = 1, .transient_local = true};
}

StatusMonitor::StatusMonitor(dds::Participant& participant, const std::string& graph,
                             std::string self, std::chrono::milliseconds lost_after,
                             HeartbeatHook hook)
    : self_(std::move(self)),
      lost_after_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(lost_after).count()),
      hook_(std::move(hook)),
      liveness_(lost_after_ns_),
      status_reader_(participant.make_reader<msg::HostStatus>(
          status_topic_name(graph), status_qos(),
          [this](const msg::HostStatus& s, const dds::SampleMeta&) {
            if (s.host() == self_) return;
            const std::lock_guard lock(mutex_);
            hosts_[s.host().to_string()] = HostSnapshot{s, wall_now_ns()};
          })),
      heartbeat_reader_(participant.make_reader<msg::Heartbeat>(
          heartbeat_topic_name(graph), to_dds(graph::default_qos("Heartbeat")),
          [this](const msg::Heartbeat& h, const dds::SampleMeta&) {
            const std::int64_t now = wall_now_ns();
            // Heartbeats sent as this host come from this process, or from another that
            // claims the same host: only the hook tells them apart.
            // A process still joining is not running yet: no "joined" before it is.
            if (h.host() != self_ && !h.joining()) {
              const std::lock_guard lock(mutex_);
              liveness_.heartbeat(h.host().to_string(),
                                  {h.machine().to_string(), h.pid(), h.started_ns()}, now);
            }
            if (hook_) hook_(h, now);
          })) {}

void StatusMonitor::record_own(const msg::HostStatus& status, std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  hosts_[status.host().to_string()] = HostSnapshot{status, now_ns};
}

std::vector<HostSnapshot> StatusMonitor::snapshots() const {
  const std::lock_guard lock(mutex_);
  std::vector<HostSnapshot> out;
  out.reserve(hosts_.size());
  for (const auto& [name, snapshot] : hosts_) out.push_back(snapshot);
  return out;
}

std::vector<LivenessEvent> StatusMonitor::poll(std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  return liveness_.poll(now_ns);
}

}  // namespace ptg::runtime
