#include "graph/runtime/latency.hpp"

#include <algorithm>
#include <cmath>

namespace ptg::runtime {

int LatencyHistogram::bucket_of(std::int64_t ns) {
  if (ns < 1000) return 0;
  const double decades = std::log10(static_cast<double>(ns) / 1000.0);
  const int b = 1 + static_cast<int>(decades * kBucketsPerDecade);
  return std::min(b, kBuckets - 1);
}

std::int64_t LatencyHistogram::upper_bound_ns(int bucket) {
  if (bucket == 0) return 1000;
  return static_cast<std::int64_t>(1000.0 *
                                   std::pow(10.0, static_cast<double>(bucket) / kBucketsPerDecade));
}

void LatencyHistogram::record(std::int64_t latency_ns) {
  if (latency_ns < 0) {
    ++negative_;
    return;
  }
  ++buckets_[static_cast<std::size_t>(bucket_of(latency_ns))];
  ++count_;
  max_ns_ = std::max(max_ns_, latency_ns);
}

void LatencyHistogram::clear() {
  *this = LatencyHistogram();
}

std::int64_t LatencyHistogram::quantile_ns(double q) const {
  if (count_ == 0) return 0;
  const auto rank =
      static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[static_cast<std::size_t>(b)];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return std::min(upper_bound_ns(b), max_ns_);
  }
  return max_ns_;
}

}  // namespace ptg::runtime
