// The live table the master prints and `ptgraph status` prints. In full: one block per host with
// its clock offset and liveness, one line per component, one per port with rates, drops and
// latency. In summary (what a rig of more than a few hosts gets): one line per host with its
// totals, then a line for the whole rig and one line per thing that needs attention (a lost
// host, a failed component, drops, errors, a clock over the limit), so that a 16-host rig fits
// a screen. A host whose last status is older than `lost_after_ns` is shown LOST; a clock
// offset beyond the graph's lan.max_clock_offset_ms (33 ms by default: one frame at 30 fps,
// seed 004) is marked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "graph/model/clock_limit.hpp"
#include "idl/fastdds/system.h"

namespace ptg::runtime {

struct HostSnapshot {
  ptg::msg::HostStatus status;
  std::int64_t received_ns = 0;  // local clock when the status arrived
};

enum class StatusView {
  kAuto,  // full up to kFullUpToHosts hosts, the summary beyond
  kFull,
  kSummary,
};
inline constexpr std::size_t kFullUpToHosts = 4;

struct StatusTableOptions {
  std::int64_t lost_after_ns = 2'000'000'000;
  double clock_limit_ms = graph::kDefaultMaxClockOffsetMs;
  StatusView view = StatusView::kAuto;
};

std::string format_status_table(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                                const StatusTableOptions& options = {});

// The same as JSON for scripts (`ptgraph status --json`), always in full: {"hosts": [{"host",
// "up", "age_s", "clock_offset_ms", ..., "components": [{..., "ports": [...]}]}]}.
std::string format_status_json(const std::vector<HostSnapshot>& hosts, std::int64_t now_ns,
                               const StatusTableOptions& options = {});

}  // namespace ptg::runtime
