// graph/dds on its own: typed writers and readers between two participants of this process.
#include <gtest/gtest.h>

#include <unistd.h>

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "graph/dds/participant.hpp"
#include "idl/msgs/header.hpp"

namespace ptg {
namespace {

std::uint32_t test_domain() {
  return 100 + static_cast<std::uint32_t>(getpid()) % 100;
}

std::string unique_topic(const std::string& name) {
  return "ptg/test/" + std::to_string(getpid()) + "/" + name;
}

template <class T>
class Collector {
 public:
  void add(const T& m) {
    std::lock_guard lock(mutex_);
    received_.push_back(m);
    cv_.notify_all();
  }
  std::vector<T> wait_for(std::size_t n) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::seconds(10), [&] { return received_.size() >= n; });
    return received_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> received_;
};

void wait_matched(const auto& writer) {
  for (int i = 0; i < 500 && writer.matched_readers() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// Readers refuse, count and tell once what does not decode as their type or breaks a bound.
TEST(MalformedSamples, AreRefusedAndCounted) {
  using ProbeType = msgs::reflect::PubSubTypeOf<msg::Probe>::type;
  auto counter = std::make_shared<dds::detail::MalformedCounter>();
  counter->participant = "test";
  dds::detail::CheckedPubSubType<msg::Probe, ProbeType> checked(counter);
  ProbeType plain;
  const auto payload_of = [](eprosima::fastdds::dds::TopicDataType& type, void* sample) {
    auto payload = std::make_unique<eprosima::fastrtps::rtps::SerializedPayload_t>(
        type.getSerializedSizeProvider(sample)());
    EXPECT_TRUE(type.serialize(sample, payload.get()));
    return payload;
  };
  msg::Probe good;
  good.index(7);
  good.payload().resize(100, 1);
  auto bytes = payload_of(plain, &good);
  msg::Probe out;
  EXPECT_TRUE(checked.deserialize(bytes.get(), &out));
  EXPECT_EQ(out.index(), 7U);
  EXPECT_EQ(counter->count.load(), 0U);

  // Cut short: the payload's length says more than the bytes hold.
  bytes->length -= 50;
  EXPECT_FALSE(checked.deserialize(bytes.get(), &out));
  EXPECT_EQ(counter->count.load(), 1U);

  // Over the IDL bound of the payload (1 MiB): Fast CDR alone would accept it.
  msg::Probe huge;
  huge.payload().resize(1048577, 2);
  auto big = payload_of(plain, &huge);
  EXPECT_FALSE(checked.deserialize(big.get(), &out));
  EXPECT_EQ(counter->count.load(), 2U);
  EXPECT_EQ(counter->types_told.size(), 1U) << "told once per type";
}

class Dds : public ::testing::TestWithParam<dds::Reach> {};

TEST_P(Dds, SamplesArriveInOrderWithTheirContents) {
  auto config = dds::loopback_config(test_domain(), "test");
  config.reach = GetParam();
  dds::Participant a(config);
  dds::Participant b(config);
  Collector<msg::Tracks> got;
  const dds::TopicQos qos{.reliable = true, .depth = 100, .transient_local = true};
  const auto topic = unique_topic(GetParam() == dds::Reach::kHost ? "tracks_shm" : "tracks_udp");
  auto reader = b.make_reader<msg::Tracks>(
      topic, qos, [&](const msg::Tracks& m, const dds::SampleMeta&) { got.add(m); });
  auto writer = a.make_writer<msg::Tracks>(topic, qos);
  wait_matched(writer);
  msgs::Stamper stamper("tracker", "world");
  for (int k = 0; k < 20; ++k) {
    msg::Tracks t;
    stamper.stamp(t, 1000 + k);
    t.items().resize(static_cast<std::size_t>(k % 3));
    for (auto& track : t.items()) track.id(static_cast<std::uint32_t>(k));
    ASSERT_TRUE(writer.write(t));
  }
  const auto received = got.wait_for(20);
  ASSERT_EQ(received.size(), 20U);
  for (std::size_t k = 0; k < received.size(); ++k) {
    EXPECT_EQ(received[k].header().seq(), k);
    EXPECT_EQ(received[k].header().stamp_ns(), 1000 + static_cast<std::int64_t>(k));
    EXPECT_EQ(received[k].items().size(), k % 3);
    for (const auto& track : received[k].items()) EXPECT_EQ(track.id(), k);
  }
}

// Plain types travel through loaned samples (writer and reader side); the contents must
// arrive intact and in order, one sample per write.
TEST_P(Dds, PlainTypesArriveIntactThroughLoans) {
  auto config = dds::loopback_config(test_domain(), "test");
  config.reach = GetParam();
  dds::Participant a(config);
  dds::Participant b(config);
  constexpr int kFrames = 20;
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::pair<std::uint64_t, bool>> got;  // seq, content as written
  const dds::TopicQos qos{.reliable = true, .depth = kFrames, .transient_local = true};
  const auto topic = unique_topic(GetParam() == dds::Reach::kHost ? "depth_shm" : "depth_udp");
  auto reader =
      b.make_reader<msg::DepthVga>(topic, qos, [&](const msg::DepthVga& d, const dds::SampleMeta&) {
        bool intact = d.width() == 640 && d.height() == 480;
        for (std::size_t i = 0; i < d.data().size() && intact; i += 997) {
          intact = d.data()[i] == static_cast<std::uint16_t>(i + d.header().seq());
        }
        const std::lock_guard lock(mutex);
        got.emplace_back(d.header().seq(), intact);
        cv.notify_all();
      });
  auto writer = a.make_writer<msg::DepthVga>(topic, qos);
  wait_matched(writer);
  auto frame = std::make_unique<msg::DepthVga>();
  frame->width(640);
  frame->height(480);
  for (std::uint64_t seq = 0; seq < kFrames; ++seq) {
    frame->header().seq(seq);
    for (std::size_t i = 0; i < frame->data().size(); ++i) {
      frame->data()[i] = static_cast<std::uint16_t>(i + seq);
    }
    ASSERT_TRUE(writer.write(*frame));
  }
  std::unique_lock lock(mutex);
  cv.wait_for(lock, std::chrono::seconds(10), [&] { return got.size() >= kFrames; });
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  for (std::uint64_t seq = 0; seq < kFrames; ++seq) {
    EXPECT_EQ(got[seq].first, seq);
    EXPECT_TRUE(got[seq].second) << "frame " << seq << " arrived altered";
  }
}

INSTANTIATE_TEST_SUITE_P(Transports, Dds, ::testing::Values(dds::Reach::kHost, dds::Reach::kLan),
                         [](const auto& p) {
                           return p.param == dds::Reach::kHost ? "SharedMemory" : "Udp";
                         });

TEST(DdsErrors, SecondTypeOnOneTopicIsRefused) {
  dds::Participant p(dds::loopback_config(test_domain(), "test"));
  const auto topic = unique_topic("mixed");
  auto w = p.make_writer<msg::Tracks>(topic);
  try {
    auto w2 = p.make_writer<msg::Detections>(topic);
    FAIL();
  } catch (const dds::DdsError& e) {
    EXPECT_STREQ(e.what(), ("topic '" + topic +
                            "' already has type ptg::msg::Tracks, cannot also carry "
                            "ptg::msg::Detections")
                               .c_str());
  }
}

TEST(DdsErrors, OverBoundSampleIsRefusedBeforeTheWire) {
  dds::Participant p(dds::loopback_config(test_domain(), "test"));
  auto w = p.make_writer<msg::HumanClouds>(unique_topic("clouds"));
  msg::HumanClouds clouds;
  clouds.items().resize(17);
  EXPECT_THROW(w.write(clouds), std::invalid_argument);
  clouds.items().resize(16);
  EXPECT_TRUE(w.write(clouds));
}

TEST(DdsErrors, ThrowingHandlerIsCountedAndTheReaderGoesOn) {
  dds::Participant p(dds::loopback_config(test_domain(), "test"));
  const auto topic = unique_topic("throwing");
  const dds::TopicQos qos{.reliable = true, .depth = 10, .transient_local = true};
  Collector<msg::Heartbeat> got;
  auto reader = p.make_reader<msg::Heartbeat>(topic, qos,
                                              [&](const msg::Heartbeat& m, const dds::SampleMeta&) {
                                                if (m.counter() % 2 == 0)
                                                  throw std::runtime_error("even counter");
                                                got.add(m);
                                              });
  auto writer = p.make_writer<msg::Heartbeat>(topic, qos);
  wait_matched(writer);
  for (std::uint64_t i = 0; i < 4; ++i) {
    msg::Heartbeat m;
    m.counter(i);
    ASSERT_TRUE(writer.write(m));
  }
  const auto received = got.wait_for(2);
  ASSERT_EQ(received.size(), 2U);
  EXPECT_EQ(received[1].counter(), 3U);
  EXPECT_EQ(reader.callback_errors(), 2U);
}

TEST(DdsErrors, ALanParticipantRefusesForbiddenTypes) {
  auto config = dds::loopback_config(test_domain(), "client1-lan");
  config.forbidden_types = {"Image", "PointCloud"};
  config.host = "client1";
  dds::Participant lan(config);
  try {
    auto w = lan.make_writer<msg::Image>(unique_topic("rgb"));
    FAIL() << "an Image writer was created on a LAN participant";
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("refusing Image on topic"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("of host client1 reaches the LAN"), std::string::npos);
  }
  EXPECT_THROW(
      lan.make_reader<msg::PointCloud>(unique_topic("points"), {},
                                       [](const msg::PointCloud&, const dds::SampleMeta&) {}),
      dds::DdsError);
  EXPECT_NO_THROW(lan.make_writer<msg::Detections>(unique_topic("dets")));

  config.reach = dds::Reach::kHost;  // shared memory only: heavy types are fine
  dds::Participant local(config);
  EXPECT_NO_THROW(local.make_writer<msg::Image>(unique_topic("rgb_local")));
}

TEST(DdsErrors, BadPeerAddressNamesIt) {
  auto config = dds::loopback_config(test_domain(), "test");
  config.peers = {"not-an-address"};
  try {
    dds::Participant p(config);
    FAIL();
  } catch (const dds::DdsError& e) {
    EXPECT_STREQ(e.what(), "participant 'test': peer 'not-an-address' is not an IPv4 address");
  }
}

}  // namespace
}  // namespace ptg
