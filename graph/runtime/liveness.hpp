// Which hosts are alive, from their heartbeats (the master reports a host as lost within 2 s,
// and its return). Fed with (host, the sending process, local receive time); polled with the
// local time, it returns what changed since the last poll. Another process on a known host is
// a restart (after a loss or not); the same process after a loss is a return (a network that
// came back). Two processes heard in turn for one host are two claimants: reported once, with
// both, instead of a restart at every heartbeat, and again when one of them is gone.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ptg::runtime {

// The process behind a heartbeat.
struct Claimant {
  std::string machine;  // the operating system's host name
  std::uint32_t pid = 0;
  std::int64_t started_ns = 0;  // wall clock when its runtime was made

  bool operator==(const Claimant&) const = default;
  auto operator<=>(const Claimant&) const = default;
};

// "pid 4711 on rig-pc-2 since 14:03:12"
std::string describe(const Claimant& claimant);

struct LivenessEvent {
  enum class Kind { kJoined, kLost, kReturned, kRestarted, kContested, kSettled };
  Kind kind;
  std::string host;
  std::int64_t at_ns;  // local time of the heartbeat, or of the poll that noticed the loss
  std::string detail;  // kContested: both claimants; kSettled: the one left
};

// "joined", "lost", "returned", "restarted", "claimed by two processes", "claimed by one
// process again".
const char* kind_name(LivenessEvent::Kind kind);

class HostLiveness {
 public:
  explicit HostLiveness(std::int64_t lost_after_ns = 2'000'000'000)
      : lost_after_ns_(lost_after_ns) {}

  void heartbeat(const std::string& host, const Claimant& from, std::int64_t received_ns);
  // Events since the last poll, in time order.
  std::vector<LivenessEvent> poll(std::int64_t now_ns);
  bool alive(const std::string& host) const;

 private:
  struct Host {
    Claimant current;
    std::int64_t last_ns = 0;
    bool lost = false;
    std::map<Claimant, std::int64_t> others;  // other claimants heard, by last receive time
    bool contested = false;
  };
  std::int64_t lost_after_ns_;
  std::map<std::string, Host> hosts_;
  std::vector<LivenessEvent> pending_;
};

}  // namespace ptg::runtime
