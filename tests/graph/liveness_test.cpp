#include <gtest/gtest.h>

#include "graph/runtime/liveness.hpp"

namespace ptg::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::vector<std::string> names(const std::vector<LivenessEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) out.push_back(e.host + " " + kind_name(e.kind));
  return out;
}

TEST(HostLiveness, LostWithinTwoSecondsThenReturned) {
  HostLiveness live;
  for (std::int64_t t = 0; t <= 1000; t += 100) {  // both hosts beat at 10 Hz for 1 s
    live.heartbeat("client1", 11, t * kMs);
    live.heartbeat("client2", 22, t * kMs);
  }
  EXPECT_EQ(names(live.poll(1000 * kMs)),
            (std::vector<std::string>{"client1 joined", "client2 joined"}));
  live.heartbeat("client1", 11, 2500 * kMs);  // client2 went silent after 1.0 s
  EXPECT_TRUE(live.poll(2900 * kMs).empty()) << "1.9 s of silence is not yet lost";
  const auto lost = live.poll(3001 * kMs);
  EXPECT_EQ(names(lost), (std::vector<std::string>{"client2 lost"}));
  EXPECT_FALSE(live.alive("client2"));
  EXPECT_TRUE(live.poll(5000 * kMs).size() == 1) << "client1 is lost now, client2 only once";
  live.heartbeat("client2", 22, 5100 * kMs);
  EXPECT_EQ(names(live.poll(5100 * kMs)), (std::vector<std::string>{"client2 returned"}));
  EXPECT_TRUE(live.alive("client2"));
}

TEST(HostLiveness, ANewPidIsARestart) {
  HostLiveness live;
  live.heartbeat("robot", 100, 0);
  live.poll(0);
  live.heartbeat("robot", 101, 500 * kMs);
  EXPECT_EQ(names(live.poll(500 * kMs)), (std::vector<std::string>{"robot restarted"}));
  // Killed, lost, started again: a restart, not a return.
  EXPECT_EQ(names(live.poll(3000 * kMs)), (std::vector<std::string>{"robot lost"}));
  live.heartbeat("robot", 102, 4000 * kMs);
  EXPECT_EQ(names(live.poll(4000 * kMs)), (std::vector<std::string>{"robot restarted"}));
  EXPECT_TRUE(live.alive("robot"));
  EXPECT_FALSE(live.alive("nowhere"));
}

}  // namespace
}  // namespace ptg::runtime
