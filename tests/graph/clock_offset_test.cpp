#include <gtest/gtest.h>

#include <random>

#include "graph/runtime/clock_offset.hpp"

namespace ptg::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// Exchanges between a master and a host whose clock is `offset` ahead, over a link with a base
// one-way latency and random queueing delays (asymmetric, up to 20 ms).
void simulate(ClockOffsetEstimator& est, std::int64_t offset, int exchanges, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int64_t> queueing(0, 20 * kMs);
  std::int64_t master_now = 1'000'000 * kMs;
  for (int i = 0; i < exchanges; ++i) {
    const std::int64_t t1 = master_now;
    const std::int64_t there = t1 + kMs / 2 + queueing(rng);
    const std::int64_t t2 = there + offset;
    const std::int64_t t3 = t2 + kMs / 10;  // host turnaround
    const std::int64_t t4 = there + kMs / 10 + kMs / 2 + queueing(rng);
    ASSERT_TRUE(est.add(t1, t2, t3, t4));
    master_now += 1000 * kMs;
  }
}

TEST(ClockOffset, MinimumDelayExchangeRecoversTheOffset) {
  ClockOffsetEstimator est;
  simulate(est, 12 * kMs, 32, 1);
  const auto e = est.estimate();
  ASSERT_TRUE(e);
  EXPECT_NEAR(static_cast<double>(e->offset_ns), 12.0 * kMs, 2.0 * kMs)
      << "queueing up to 20 ms each way; the least delayed exchange is within a few ms";
  EXPECT_FALSE(est.warning()) << "12 ms is inside one frame at 30 fps";
}

TEST(ClockOffset, WarnsBeyondOneFrame) {
  ClockOffsetEstimator est;
  simulate(est, -80 * kMs, 32, 2);
  ASSERT_TRUE(est.estimate());
  EXPECT_NEAR(static_cast<double>(est.estimate()->offset_ns), -80.0 * kMs, 2.0 * kMs);
  EXPECT_TRUE(est.warning());
}

TEST(ClockOffset, ClockJumpsAreRefusedAndCounted) {
  ClockOffsetEstimator est;
  EXPECT_FALSE(est.add(100, 50, 40, 200));   // host answered before it received
  EXPECT_FALSE(est.add(100, 150, 160, 90));  // back before it left
  EXPECT_FALSE(est.add(0, 0, 1000, 10));     // turnaround longer than the round trip
  EXPECT_EQ(est.refused(), 3U);
  EXPECT_FALSE(est.estimate());
  EXPECT_FALSE(est.warning());
}

TEST(ClockOffset, OldExchangesLeaveTheWindow) {
  ClockOffsetEstimator est(4);
  simulate(est, 5 * kMs, 4, 3);
  simulate(est, 50 * kMs, 4, 4);  // the host's clock was stepped
  const auto e = est.estimate();
  ASSERT_TRUE(e);
  // Only the new exchanges count; the truth lies within half the round trip of the estimate.
  EXPECT_NEAR(static_cast<double>(e->offset_ns), 50.0 * kMs, static_cast<double>(e->delay_ns) / 2);
  EXPECT_EQ(e->samples, 4U);
}

}  // namespace
}  // namespace ptg::runtime
