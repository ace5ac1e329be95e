// Listens to every host of a graph: their 1 Hz HostStatus and their heartbeats. Keeps the last
// status of each host and tells when a host joins, is lost (no heartbeat for `lost_after`),
// returns or restarts. The hosts themselves, `ptgraph status` and the `--local` supervisor use
// it; it only reads.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graph/dds/participant.hpp"
#include "graph/runtime/liveness.hpp"
#include "graph/runtime/status_table.hpp"
#include "idl/fastdds/system.h"

namespace ptg::runtime {

// The status topic keeps each host's last report for late joiners: `ptgraph status` started
// any time gets every live host's status as soon as it is matched, not a second later.
dds::TopicQos status_qos();

class StatusMonitor {
 public:
  // Called on a DDS thread for each heartbeat, with the local wall receive time: those of the
  // other hosts, and those sent as `self` (this process's own, or another process's claiming
  // the same host).
  using HeartbeatHook = std::function<void(const msg::Heartbeat&, std::int64_t received_ns)>;

  // `self`: this process's host, left out of the liveness ("" for an observer).
  StatusMonitor(dds::Participant& participant, const std::string& graph, std::string self,
                std::chrono::milliseconds lost_after, HeartbeatHook hook = {});

  // This host's own status, recorded without a round trip through DDS.
  void record_own(const msg::HostStatus& status, std::int64_t now_ns);
  // The last status of every host heard from, by host name.
  std::vector<HostSnapshot> snapshots() const;
  // Liveness changes since the last poll.
  std::vector<LivenessEvent> poll(std::int64_t now_ns);
  std::int64_t lost_after_ns() const { return lost_after_ns_; }

 private:
  std::string self_;
  std::int64_t lost_after_ns_;
  HeartbeatHook hook_;
  mutable std::mutex mutex_;
  std::map<std::string, HostSnapshot> hosts_;
  HostLiveness liveness_;
  // Readers last: destroyed first, so no callback runs into the members above.
  dds::Reader<msg::HostStatus> status_reader_;
  dds::Reader<msg::Heartbeat> heartbeat_reader_;
};

}  // namespace ptg::runtime
