// Which hosts are alive, from their heartbeats (the master reports a host as lost
// within 2 s, and its return). Fed with (host, pid, local receive time); polled with the local
// time, it returns what changed since the last poll. A new pid on a known host is a restart
// (after a loss or not); the same pid after a loss is a return (a network that came back).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ptg::runtime {

struct LivenessEvent {
  enum class Kind { kJoined, kLost, kReturned, kRestarted };
  Kind kind;
  std::string host;
  std::int64_t at_ns;  // local time of the heartbeat, or of the poll that noticed the loss
};

const char* kind_name(LivenessEvent::Kind kind);  // "joined", "lost", "returned", "restarted"

class HostLiveness {
 public:
  explicit HostLiveness(std::int64_t lost_after_ns = 2'000'000'000)
      : lost_after_ns_(lost_after_ns) {}

  void heartbeat(const std::string& host, std::uint32_t pid, std::int64_t received_ns);
  // Events since the last poll, in time order.
  std::vector<LivenessEvent> poll(std::int64_t now_ns);
  bool alive(const std::string& host) const;

 private:
  struct Host {
    std::uint32_t pid = 0;
    std::int64_t last_ns = 0;
    bool lost = false;
  };
  std::int64_t lost_after_ns_;
  std::map<std::string, Host> hosts_;
  std::vector<LivenessEvent> pending_;
};

}  // namespace ptg::runtime
