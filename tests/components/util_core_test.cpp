// The plain C++ cores of the utility components: stream completeness and the test pattern.
#include <gtest/gtest.h>

#include <vector>

#include "components/util/core/probe_check.hpp"
#include "components/util/core/test_pattern.hpp"

namespace ptg::util {
namespace {

TEST(ProbeCheck, AnInOrderStreamIsCompleteInConstantMemory) {
  ProbeCheck check;
  for (std::uint64_t i = 0; i < 100000; ++i) check.add("s", i, 1000);
  const auto r = check.report();
  ASSERT_EQ(r.size(), 1U);
  EXPECT_EQ(r[0].received, 100000U);
  EXPECT_EQ(r[0].missing, 0U);
  EXPECT_TRUE(r[0].complete_in_order());
  EXPECT_EQ(r[0].latency_p50_ns, 1000);
}

TEST(ProbeCheck, CountsGapsDuplicatesAndReordering) {
  ProbeCheck check;
  for (const std::uint64_t i : {0, 1, 2, 5, 4, 4, 7, 3}) check.add("s", i, 0);
  const auto r = check.report()[0];
  EXPECT_EQ(r.received, 7U);      // 0 1 2 3 4 5 7
  EXPECT_EQ(r.duplicates, 1U);    // the second 4
  EXPECT_EQ(r.missing, 1U);       // 6
  EXPECT_EQ(r.out_of_order, 3U);  // 4 after 5, 4 again after 5, 3 after 7
  EXPECT_EQ(r.first_index, 0U);
  EXPECT_EQ(r.last_index, 7U);
  EXPECT_FALSE(r.complete_in_order());
}

TEST(ProbeCheck, AStreamJoinedLateStartsAtItsFirstIndex) {
  ProbeCheck check;
  for (std::uint64_t i = 40; i < 60; ++i) check.add("late", i, 0);
  for (std::uint64_t i = 0; i < 3; ++i) check.add("early", i, 0);
  const auto r = check.report();
  ASSERT_EQ(r.size(), 2U);
  EXPECT_EQ(r[0].source, "early");
  EXPECT_EQ(r[1].first_index, 40U);
  EXPECT_EQ(r[1].missing, 0U);
  EXPECT_TRUE(r[1].complete_in_order());
}

TEST(ProbeCheck, LatencyQuantilesFromTheSamples) {
  ProbeCheck check;
  for (std::uint64_t i = 0; i < 100; ++i)
    check.add("s", i, static_cast<std::int64_t>(i + 1) * 1000);
  const auto r = check.report()[0];
  EXPECT_NEAR(static_cast<double>(r.latency_p50_ns), 50500, 600);
  EXPECT_NEAR(static_cast<double>(r.latency_p99_ns), 99000, 1100);
  EXPECT_EQ(r.latency_max_ns, 100000);
  const auto yaml = to_yaml(check.report());
  EXPECT_NE(yaml.find("  - source: s\n    received: 100\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("latency_max_ms: 0.100"), std::string::npos) << yaml;
}

TEST(TestPattern, RoundTripsTheFrameNumber) {
  std::vector<std::uint8_t> image(320 * 240 * 3);
  for (const std::uint64_t frame : {0ULL, 1ULL, 12345ULL, 0xFFFFFFFFFFFFULL}) {
    draw_test_pattern(image, 320, 240, frame);
    EXPECT_EQ(read_test_pattern(image, 320, 240), frame);
  }
}

TEST(TestPattern, RefusesDamagedFrames) {
  std::vector<std::uint8_t> image(320 * 240 * 3);
  draw_test_pattern(image, 320, 240, 77);
  auto torn = image;
  // The lower half from another frame, as a torn buffer would be.
  std::vector<std::uint8_t> other(image.size());
  draw_test_pattern(other, 320, 240, 78);
  std::copy(other.begin() + static_cast<std::ptrdiff_t>(other.size() / 2), other.end(),
            torn.begin() + static_cast<std::ptrdiff_t>(torn.size() / 2));
  EXPECT_EQ(read_test_pattern(torn, 320, 240), std::nullopt);
  auto grey_bit = image;
  grey_bit[3 * 10] = grey_bit[3 * 10 + 1] = grey_bit[3 * 10 + 2] = 128;
  EXPECT_EQ(read_test_pattern(grey_bit, 320, 240), std::nullopt);
  EXPECT_EQ(read_test_pattern(std::vector<std::uint8_t>(10), 320, 240), std::nullopt);
  EXPECT_EQ(read_test_pattern(std::vector<std::uint8_t>(320 * 240 * 3), 320, 240), std::nullopt);
}

}  // namespace
}  // namespace ptg::util
