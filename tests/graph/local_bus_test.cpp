#include <gtest/gtest.h>

#include <latch>

#include "graph/runtime/local_bus.hpp"

namespace ptg::runtime {
namespace {

struct Frame {
  std::vector<std::uint8_t> pixels;
};

TEST(LocalBus, EveryReaderGetsTheSameImmutableMessage) {
  std::latch done(3);
  std::vector<const Frame*> seen(3, nullptr);
  ThreadPool pool(2);  // after what its jobs use: joined first
  LocalBus bus;
  std::vector<std::shared_ptr<InputPort<Shared<Frame>>>> ports;
  for (std::size_t i = 0; i < 3; ++i) {
    ports.push_back(
        InputPort<Shared<Frame>>::create(Strand::create(pool), 2, [&, i](const Shared<Frame>& f) {
          seen[i] = f.get();
          done.count_down();
        }));
    bus.subscribe<Frame>("kinect1/rgb", ports.back());
  }
  const auto frame = std::make_shared<const Frame>(Frame{std::vector<std::uint8_t>(6220800, 1)});
  EXPECT_EQ(bus.publish<Frame>("kinect1/rgb", frame), 3U);
  done.wait();
  for (const auto* p : seen) EXPECT_EQ(p, frame.get()) << "copied for a reader";
  EXPECT_EQ(bus.publish<Frame>("nobody/listens", frame), 0U);
}

TEST(LocalBus, ATopicCarriesOneType) {
  ThreadPool pool(1);
  LocalBus bus;
  bus.subscribe<Frame>(
      "t", InputPort<Shared<Frame>>::create(Strand::create(pool), 1, [](const Shared<Frame>&) {}));
  EXPECT_THROW(bus.publish<int>("t", std::make_shared<const int>(1)), std::invalid_argument);
}

}  // namespace
}  // namespace ptg::runtime
