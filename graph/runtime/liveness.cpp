#include "graph/runtime/liveness.hpp"

#include <algorithm>
#include <array>
#include <ctime>

namespace ptg::runtime {

std::string describe(const Claimant& c) {
  const std::time_t seconds = static_cast<std::time_t>(c.started_ns / 1'000'000'000);
  std::tm local{};
  localtime_r(&seconds, &local);
  std::array<char, 16> since{};
  std::strftime(since.data(), since.size(), "%H:%M:%S", &local);
  return "pid " + std::to_string(c.pid) + " on " + (c.machine.empty() ? "?" : c.machine) +
         " since " + since.data();
}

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
    case LivenessEvent::Kind::kContested:
      return "claimed by two processes";
    case LivenessEvent::Kind::kSettled:
      return "claimed by one process again";
  }
  return "?";
}

void HostLiveness::heartbeat(const std::string& host, const Claimant& from,
                             std::int64_t received_ns) {
  auto [it, inserted] = hosts_.try_emplace(host);
  auto& h = it->second;
  if (inserted) {
    pending_.push_back({LivenessEvent::Kind::kJoined, host, received_ns, {}});
    h.current = from;
  } else if (h.current == from) {
    if (h.lost) pending_.push_back({LivenessEvent::Kind::kReturned, host, received_ns, {}});
  } else if (const auto other = h.others.find(from); other != h.others.end()) {
    // A claimant replaced earlier speaks again: two processes run for one host.
    other->second = std::max(other->second, received_ns);
    if (!h.contested) {
      h.contested = true;
      pending_.push_back({LivenessEvent::Kind::kContested, host, received_ns,
                          describe(h.current) + " and " + describe(from)});
    }
    return;
  } else {
    // Another process: a restart, whether or not the old one was seen to go. Should the old
    // one speak again, the two are claimants.
    if (!h.contested) pending_.push_back({LivenessEvent::Kind::kRestarted, host, received_ns, {}});
    if (!h.lost) h.others[h.current] = h.last_ns;
    h.current = from;
  }
  h.last_ns = std::max(h.last_ns, received_ns);
  h.lost = false;
}

std::vector<LivenessEvent> HostLiveness::poll(std::int64_t now_ns) {
  for (auto& [name, h] : hosts_) {
    std::erase_if(h.others, [&](const auto& o) { return now_ns - o.second > lost_after_ns_; });
    if (!h.lost && now_ns - h.last_ns > lost_after_ns_) {
      if (!h.others.empty()) {
        // The current claimant went; the newest other one goes on.
        const auto newest =
            std::max_element(h.others.begin(), h.others.end(),
                             [](const auto& a, const auto& b) { return a.second < b.second; });
        h.current = newest->first;
        h.last_ns = newest->second;
        h.others.erase(newest);
      } else {
        h.lost = true;
        pending_.push_back({LivenessEvent::Kind::kLost, name, now_ns, {}});
      }
    }
    if (h.contested && h.others.empty()) {
      h.contested = false;
      pending_.push_back({LivenessEvent::Kind::kSettled, name, now_ns, describe(h.current)});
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
