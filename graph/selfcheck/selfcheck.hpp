// `ptgraph selfcheck`: proves that a message goes from one process to another over DDS on this
// machine, and back, checked by content.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace ptg::graph {

struct SelfCheckOptions {
  std::string executable;  // this program, started again as the echo process
  std::uint32_t messages = 20;
  std::chrono::milliseconds timeout{10000};
  std::uint32_t domain = 0;  // 0: picked from the process id, so that runs don't meet
};

// The pinging side: starts `executable selfcheck --echo ...`, sends `messages` heartbeats,
// checks each echo. Returns 0 when every echo came back intact, 1 otherwise; tells why on out.
int run_selfcheck(const SelfCheckOptions& options, std::ostream& out);

// The echo side: answers every ping on `topic`/ping on `topic`/pong until `messages` were
// echoed or the timeout passed. Returns 0 when all were echoed.
int run_selfcheck_echo(std::uint32_t domain, const std::string& topic, std::uint32_t messages,
                       std::chrono::milliseconds timeout, std::ostream& out);

}  // namespace ptg::graph
