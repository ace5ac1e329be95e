// The live table the master prints (and `ptgraph status` will): one block per host with its
// clock offset and liveness, one line per component, one per port with rates, drops and
// latency. A host whose last status is older than `lost_after_ns` is shown LOST; a clock
// offset beyond 33 ms is marked (one frame at 30 fps, seed 004).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "idl/fastdds/system.h"

namespace ptg::runtime {

struct HostSnapshot {
  ptg::msg::HostStatus status;
  std::int64_t received_ns = 0;  // local clock when the status arrived
};

std::string format_status_table(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                                std::int64_t lost_after_ns = 2'000'000'000);

// The same as JSON for scripts (`ptgraph status --json`): {"hosts": [{"host", "up", "age_s",
// "clock_offset_ms", ..., "components": [{..., "ports": [...]}]}]}.
std::string format_status_json(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                               std::int64_t lost_after_ns = 2'000'000'000);

}  // namespace ptg::runtime
