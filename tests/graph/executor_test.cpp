// Strands run one component's callbacks one at a time and in order; a full input queue drops
// its oldest message and counts it; a blocked component does not hold up another. No timing is
// asserted: the tests synchronise on latches.
#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <map>
#include <mutex>

#include "graph/runtime/executor.hpp"

namespace ptg::runtime {
namespace {

// Counters are updated after a handler returns: wait until they settle (a bound only against a
// hang, no timing is asserted).
template <class Port, class Pred>
PortCounters settled(const Port& port, Pred pred) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  auto c = port->counters();
  while (!pred(c) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::yield();
    c = port->counters();
  }
  return c;
}

TEST(Strand, NeverRunsTwoTasksOfOneStrandAtOnceAndKeepsOrder) {
  constexpr int kStrands = 6;
  constexpr int kTasks = 2000;
  std::vector<std::shared_ptr<Strand>> strands;
  std::vector<std::atomic<int>> active(kStrands);
  std::vector<std::vector<int>> order(kStrands);
  std::atomic<int> overlaps{0};
  std::latch done(kStrands * kTasks);
  ThreadPool pool(4);  // after what its jobs use: joined first
  for (int s = 0; s < kStrands; ++s) strands.push_back(Strand::create(pool));
  for (int t = 0; t < kTasks; ++t) {
    for (int s = 0; s < kStrands; ++s) {
      strands[static_cast<std::size_t>(s)]->post([&, s, t] {
        if (active[static_cast<std::size_t>(s)].fetch_add(1) != 0) ++overlaps;
        order[static_cast<std::size_t>(s)].push_back(t);  // safe only if exclusive
        active[static_cast<std::size_t>(s)].fetch_sub(1);
        done.count_down();
      });
    }
  }
  done.wait();
  EXPECT_EQ(overlaps.load(), 0);
  for (const auto& o : order) {
    ASSERT_EQ(o.size(), static_cast<std::size_t>(kTasks));
    for (int t = 0; t < kTasks; ++t) ASSERT_EQ(o[static_cast<std::size_t>(t)], t);
  }
}

// Message 0 keeps the component busy while 1..9 arrive at a queue of 3; returns what was
// handled, in order, and the port's counters.
std::pair<std::vector<int>, PortCounters> flood_a_busy_port(DropPolicy policy) {
  ThreadPool pool(2);  // after what its jobs use: joined first
  auto strand = Strand::create(pool);
  std::latch first_taken(1);
  std::latch release(1);
  std::mutex mutex;
  std::vector<int> got;
  std::latch all_handled(4);
  auto port = InputPort<int>::create(
      strand, 3,
      [&](const int& m) {
        if (m == 0) {
          first_taken.count_down();
          release.wait();  // the component is busy with message 0
        }
        std::lock_guard lock(mutex);
        got.push_back(m);
        all_handled.count_down();
      },
      {}, policy);
  port->deliver(0);
  first_taken.wait();
  for (int m = 1; m < 10; ++m) port->deliver(m);
  release.count_down();
  all_handled.wait();
  const auto c = settled(port, [](const PortCounters& k) { return k.handled == 4; });
  return {got, c};
}

TEST(InputPort, FullQueueDropsTheOldestAndCountsIt) {
  const auto [got, c] = flood_a_busy_port(DropPolicy::kOldest);
  EXPECT_EQ(got, (std::vector<int>{0, 7, 8, 9}));  // 1..6 dropped
  EXPECT_EQ(c.received, 10U);
  EXPECT_EQ(c.dropped, 6U);
  EXPECT_EQ(c.handled, 4U);
}

TEST(InputPort, DropNewestKeepsWhatIsQueued) {
  const auto [got, c] = flood_a_busy_port(DropPolicy::kNewest);
  EXPECT_EQ(got, (std::vector<int>{0, 1, 2, 3}));  // 4..9 refused
  EXPECT_EQ(c.received, 10U);
  EXPECT_EQ(c.dropped, 6U);
}

TEST(InputPort, InlineHandlersRunOnTheDeliveringThreadOnlyWhenTheStrandIsIdle) {
  ThreadPool pool(2);
  auto strand = Strand::create(pool);
  std::mutex mutex;
  std::vector<std::pair<int, std::thread::id>> got;
  auto port = InputPort<int>::create(
      strand, 8,
      [&](const int& m) {
        const std::lock_guard lock(mutex);
        got.emplace_back(m, std::this_thread::get_id());
      },
      {}, DropPolicy::kOldest, /*run_inline=*/true);
  port->deliver(1);  // idle: handled here, before deliver returns
  {
    const std::lock_guard lock(mutex);
    ASSERT_EQ(got.size(), 1U);
    EXPECT_EQ(got[0].second, std::this_thread::get_id());
  }
  // The strand busy with another task: the message waits for it, on the pool, in order.
  std::latch busy(1);
  std::latch release(1);
  strand->post([&] {
    busy.count_down();
    release.wait();
  });
  busy.wait();
  port->deliver(2);
  port->deliver(3);
  release.count_down();
  settled(port, [](const PortCounters& k) { return k.handled == 3; });
  const std::lock_guard lock(mutex);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(got[1].first, 2);
  EXPECT_EQ(got[2].first, 3);
  EXPECT_NE(got[1].second, std::this_thread::get_id());
}

TEST(InputPort, ASlowComponentDoesNotBlockAFastOne) {
  std::latch release(1);
  std::latch slow_started(1);
  std::atomic<bool> started{false};
  std::latch fast_done(500);
  ThreadPool pool(2);  // after what its jobs use: joined first
  auto slow = InputPort<int>::create(Strand::create(pool), 2, [&](const int&) {
    if (!started.exchange(true)) slow_started.count_down();
    release.wait();
  });
  auto fast = InputPort<int>::create(Strand::create(pool), 1000,
                                     [&](const int&) { fast_done.count_down(); });
  slow->deliver(1);
  slow_started.wait();
  for (int m = 0; m < 500; ++m) {
    fast->deliver(m);
    slow->deliver(m);  // piles up on the slow side only
  }
  fast_done.wait();  // would hang if the slow component held the fast one up
  EXPECT_EQ(settled(fast, [](const PortCounters& k) { return k.handled == 500; }).handled, 500U);
  EXPECT_EQ(slow->counters().dropped, 498U);
  release.count_down();
}

TEST(InputPort, AThrowingHandlerIsCountedAndTheNextMessageStillArrives) {
  std::vector<std::string> errors;
  std::latch handled(2);
  ThreadPool pool(1);  // after what its jobs use: joined first
  auto port = InputPort<int>::create(
      Strand::create(pool), 10,
      [&](const int& m) {
        if (m == 1) throw std::runtime_error("bad frame");
        handled.count_down();
      },
      [&](const std::string& what) { errors.push_back(what); });
  port->deliver(0);
  port->deliver(1);
  port->deliver(2);
  handled.wait();
  const auto c = settled(port, [](const PortCounters& k) { return k.handled == 2; });
  EXPECT_EQ(c.failed, 1U);
  EXPECT_EQ(c.handled, 2U);
  EXPECT_EQ(errors, (std::vector<std::string>{"bad frame"}));
}

TEST(InputPort, SharedMessagesAreNotCopiedPerReader) {
  const auto message = std::make_shared<const std::vector<std::uint8_t>>(6220800, 7);
  std::latch done(2);
  std::vector<const void*> seen(2);
  ThreadPool pool(2);  // after what its jobs use: joined first
  auto reader = [&](int i) {
    return InputPort<std::shared_ptr<const std::vector<std::uint8_t>>>::create(
        Strand::create(pool), 2, [&, i](const auto& m) {
          seen[static_cast<std::size_t>(i)] = m->data();
          done.count_down();
        });
  };
  auto a = reader(0);
  auto b = reader(1);
  a->deliver(message);
  b->deliver(message);
  done.wait();
  EXPECT_EQ(seen[0], message->data());
  EXPECT_EQ(seen[1], message->data());
}

}  // namespace
}  // namespace ptg::runtime
