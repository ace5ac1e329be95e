#include "graph/runtime/liveness.hpp"

#include <algorithm>

namespace ptg::runtime {

const char* kind_name(LivenessEvent::Kind kind) {
  switch (kind) {
    case LivenessEvent::Kind::kJoined:
      return "joined";
    case LivenessEvent::Kind::kLost:
      return "lost";
    case LivenessEvent::Kind::kReturned:
      return "returned";
    case LivenessEvent::Kind::kRestarted:
      return "restarted";
  }
  return "?";
}

void HostLiveness::heartbeat(const std::string& host, std::uint32_t pid, std::int64_t received_ns) {
  auto [it, inserted] = hosts_.try_emplace(host);
  auto& h = it->second;
  if (inserted) {
    pending_.push_back({LivenessEvent::Kind::kJoined, host, received_ns});
  } else if (h.lost && h.pid == pid) {
    pending_.push_back({LivenessEvent::Kind::kReturned, host, received_ns});
  } else if (h.pid != pid) {  // a new process, whether or not the old one was seen to go
    pending_.push_back({LivenessEvent::Kind::kRestarted, host, received_ns});
  }
  h.pid = pid;
  h.last_ns = std::max(h.last_ns, received_ns);
  h.lost = false;
}

std::vector<LivenessEvent> HostLiveness::poll(std::int64_t now_ns) {
  for (auto& [name, h] : hosts_) {
    if (!h.lost && now_ns - h.last_ns > lost_after_ns_) {
      h.lost = true;
      pending_.push_back({LivenessEvent::Kind::kLost, name, now_ns});
    }
  }
  std::vector<LivenessEvent> events;
  events.swap(pending_);
  std::stable_sort(
      events.begin(), events.end(),
      [](const LivenessEvent& a, const LivenessEvent& b) { return a.at_ns < b.at_ns; });
  return events;
}

bool HostLiveness::alive(const std::string& host) const {
  const auto it = hosts_.find(host);
  return it != hosts_.end() && !it->second.lost;
}

}  // namespace ptg::runtime
