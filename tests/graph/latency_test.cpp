#include <gtest/gtest.h>

#include <random>

#include "graph/runtime/latency.hpp"

namespace ptg::runtime {
namespace {

TEST(LatencyHistogram, QuantilesWithinABucket) {
  LatencyHistogram h;
  // 1 ms .. 100 ms uniformly: p50 ~ 50.5 ms, p99 ~ 99 ms.
  for (int i = 1; i <= 100; ++i) h.record(static_cast<std::int64_t>(i) * 1'000'000);
  EXPECT_EQ(h.count(), 100U);
  EXPECT_NEAR(static_cast<double>(h.quantile_ns(0.5)), 50e6, 50e6 * 0.06);
  EXPECT_NEAR(static_cast<double>(h.quantile_ns(0.99)), 99e6, 99e6 * 0.06);
  EXPECT_EQ(h.quantile_ns(1.0), 100'000'000) << "never above the largest sample";
  EXPECT_EQ(h.max_ns(), 100'000'000);
}

TEST(LatencyHistogram, HeavyTailShowsInP99NotP50) {
  LatencyHistogram h;
  std::mt19937 rng(7);
  for (int i = 0; i < 10000; ++i) {
    h.record(i % 100 == 0 ? 400'000'000 : 2'000'000 + static_cast<std::int64_t>(rng() % 1000));
  }
  EXPECT_LT(h.quantile_ns(0.5), 2'200'000);
  EXPECT_GT(h.quantile_ns(0.995), 350'000'000);
}

TEST(LatencyHistogram, NegativeLatenciesAreCountedApart) {
  LatencyHistogram h;
  h.record(-5'000'000);
  h.record(3'000);
  EXPECT_EQ(h.negative(), 1U);
  EXPECT_EQ(h.count(), 1U);
  EXPECT_EQ(h.quantile_ns(0.5), 3'000);
  h.clear();
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.quantile_ns(0.99), 0);
}

}  // namespace
}  // namespace ptg::runtime
