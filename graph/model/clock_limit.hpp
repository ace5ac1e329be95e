// How far a host's clock may be from the master's before the rig warns (run, status, spy) and
// preflight fails: one frame at 30 fps (seed 004). The graph's lan.max_clock_offset_ms sets it.
#pragma once

namespace ptg::graph {

inline constexpr double kDefaultMaxClockOffsetMs = 33.0;

}  // namespace ptg::graph
