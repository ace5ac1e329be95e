// Receive latency of a port (now minus acquisition stamp), for the 1 Hz status: a histogram
// with logarithmic buckets (about 2.5% wide, 1 us to 1000 s) that answers p50 / p99 in
// constant memory however many messages arrive. Negative latencies (a sender's clock ahead of
// ours) are counted apart: they say that clocks disagree, not how late data is.
#pragma once

#include <array>
#include <cstdint>

namespace ptg::runtime {

class LatencyHistogram {
 public:
  void record(std::int64_t latency_ns);
  void clear();

  std::uint64_t count() const { return count_; }        // non-negative samples
  std::uint64_t negative() const { return negative_; }  // samples from the future
  std::int64_t max_ns() const { return max_ns_; }
  // The q-quantile (0 < q <= 1) of the non-negative samples, to within a bucket (~2.5%);
  // 0 when there are none.
  std::int64_t quantile_ns(double q) const;

 private:
  static constexpr int kBucketsPerDecade = 40;
  static constexpr int kDecades = 9;                                 // 1 us .. 1000 s
  static constexpr int kBuckets = kBucketsPerDecade * kDecades + 1;  // + one for < 1 us
  static int bucket_of(std::int64_t ns);
  static std::int64_t upper_bound_ns(int bucket);

  std::array<std::uint32_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  std::uint64_t negative_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace ptg::runtime
