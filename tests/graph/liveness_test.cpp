#include <gtest/gtest.h>

#include "graph/runtime/liveness.hpp"

namespace ptg::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A process on machine "pc", started at `pid` seconds.
Claimant process(std::uint32_t pid) {
  return {"pc", pid, static_cast<std::int64_t>(pid) * 1'000'000'000};
}

std::vector<std::string> names(const std::vector<LivenessEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) out.push_back(e.host + " " + kind_name(e.kind));
  return out;
}

TEST(HostLiveness, LostWithinTwoSecondsThenReturned) {
  HostLiveness live;
  for (std::int64_t t = 0; t <= 1000; t += 100) {  // both hosts beat at 10 Hz for 1 s
    live.heartbeat("client1", process(11), t * kMs);
    live.heartbeat("client2", process(22), t * kMs);
  }
  EXPECT_EQ(names(live.poll(1000 * kMs)),
            (std::vector<std::string>{"client1 joined", "client2 joined"}));
  live.heartbeat("client1", process(11), 2500 * kMs);  // client2 went silent after 1.0 s
  EXPECT_TRUE(live.poll(2900 * kMs).empty()) << "1.9 s of silence is not yet lost";
  const auto lost = live.poll(3001 * kMs);
  EXPECT_EQ(names(lost), (std::vector<std::string>{"client2 lost"}));
  EXPECT_FALSE(live.alive("client2"));
  EXPECT_TRUE(live.poll(5000 * kMs).size() == 1) << "client1 is lost now, client2 only once";
  live.heartbeat("client2", process(22), 5100 * kMs);
  EXPECT_EQ(names(live.poll(5100 * kMs)), (std::vector<std::string>{"client2 returned"}));
  EXPECT_TRUE(live.alive("client2"));
}

TEST(HostLiveness, AnotherProcessIsARestart) {
  HostLiveness live;
  live.heartbeat("robot", process(100), 0);
  live.poll(0);
  live.heartbeat("robot", process(101), 500 * kMs);
  EXPECT_EQ(names(live.poll(500 * kMs)), (std::vector<std::string>{"robot restarted"}));
  // Killed, lost, started again: a restart, not a return.
  EXPECT_EQ(names(live.poll(3000 * kMs)), (std::vector<std::string>{"robot lost"}));
  live.heartbeat("robot", process(102), 4000 * kMs);
  EXPECT_EQ(names(live.poll(4000 * kMs)), (std::vector<std::string>{"robot restarted"}));
  EXPECT_TRUE(live.alive("robot"));
  EXPECT_FALSE(live.alive("nowhere"));
  // The same pid on another machine is another process.
  live.heartbeat("robot", {"other-pc", 102, 102'000'000'000}, 4100 * kMs);
  EXPECT_EQ(names(live.poll(4100 * kMs)), (std::vector<std::string>{"robot restarted"}));
}

// Two processes for one host, heartbeats in turn at 4 Hz each for 10 s: one restart (the second
// looked like one), then two claimants, once; when the first stops, one claimant again.
TEST(HostLiveness, TwoProcessesOfOneHostAreTwoClaimantsNotEndlessRestarts) {
  HostLiveness live;
  std::vector<LivenessEvent> events;
  for (std::int64_t t = 0; t < 10'000; t += 125) {
    live.heartbeat("client2", process(t < 250 || t % 250 == 0 ? 7 : 8), t * kMs);
    for (auto& e : live.poll(t * kMs)) events.push_back(e);
  }
  EXPECT_EQ(names(events), (std::vector<std::string>{"client2 joined", "client2 restarted",
                                                     "client2 claimed by two processes"}));
  EXPECT_EQ(events.back().detail, describe(process(8)) + " and " + describe(process(7)));
  EXPECT_EQ(describe(process(8)).substr(0, 12), "pid 8 on pc ");
  // Process 7 stops; 8 goes on.
  events.clear();
  for (std::int64_t t = 10'000; t < 14'000; t += 250) {
    live.heartbeat("client2", process(8), t * kMs);
    for (auto& e : live.poll(t * kMs)) events.push_back(e);
  }
  EXPECT_EQ(names(events), (std::vector<std::string>{"client2 claimed by one process again"}));
  EXPECT_EQ(events.back().detail, describe(process(8)));
  EXPECT_TRUE(live.alive("client2"));
}

}  // namespace
}  // namespace ptg::runtime
