// Completeness and order of a numbered stream (util.probe_sink, the runtime's delivery tests):
// per source, how many arrived, how many are missing, duplicated or out of order, and the
// receive latency. Plain C++; fed one (source, index, latency) per message.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ptg::util {

struct StreamReport {
  std::string source;
  std::uint64_t received = 0;
  std::uint64_t first_index = 0;
  std::uint64_t last_index = 0;  // the highest index seen
  std::uint64_t missing = 0;     // indices between first and last never seen
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;  // arrived after a higher index
  std::int64_t latency_p50_ns = 0;
  std::int64_t latency_p99_ns = 0;
  std::int64_t latency_max_ns = 0;
  bool complete_in_order() const {
    return received > 0 && missing == 0 && duplicates == 0 && out_of_order == 0;
  }
};

class ProbeCheck {
 public:
  void add(const std::string& source, std::uint64_t index, std::int64_t latency_ns);
  std::vector<StreamReport> report() const;  // by source name
  std::uint64_t total() const { return total_; }

 private:
  struct Stream {
    std::uint64_t received = 0;
    std::uint64_t first = 0;
    std::uint64_t highest = 0;
    std::uint64_t duplicates = 0;
    std::uint64_t out_of_order = 0;
    // Indices seen, as ranges [begin, end), merged as they fill: constant memory for an
    // in-order stream however long.
    std::map<std::uint64_t, std::uint64_t> seen;
    std::vector<std::int64_t> latencies_ns;  // a bounded reservoir
    std::uint64_t latency_count = 0;
    std::int64_t latency_max_ns = 0;
  };
  static bool mark_seen(Stream& s, std::uint64_t index);  // false when already seen

  std::map<std::string, Stream> streams_;
  std::uint64_t total_ = 0;
  std::uint64_t reservoir_state_ = 0x9E3779B97F4A7C15ULL;
};

// The report as YAML, one mapping per source (the probe sink's file format).
std::string to_yaml(const std::vector<StreamReport>& reports);

}  // namespace ptg::util
