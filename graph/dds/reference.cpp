#include "graph/dds/reference.hpp"

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "idl/fastdds/plainPubSubTypes.h"
#include "idl/fastdds/systemPubSubTypes.h"

namespace ptg::dds::reference {

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kFrameBytes = std::size_t{1920} * 1080 * 3;

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

class Listener final : public fdds::DataReaderListener {
 public:
  explicit Listener(std::function<void(fdds::DataReader*)> f) : f_(std::move(f)) {}
  void on_data_available(fdds::DataReader* reader) override { f_(reader); }

 private:
  std::function<void(fdds::DataReader*)> f_;
};

// One participant with one topic type, a publisher and a subscriber; deleted with everything
// it contains.
class Bare {
 public:
  Bare(std::uint32_t domain, fdds::TopicDataType* type) : type_(type) {
    fdds::DomainParticipantQos qos;
    qos.name("bench");
    auto& transport = qos.transport();
    transport.use_builtin_transports = false;
    transport.send_socket_buffer_size = 4U << 20U;
    transport.listen_socket_buffer_size = 4U << 20U;
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = 4U << 20U;
    udp->receiveBufferSize = 4U << 20U;
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->maxInitialPeersRange = 32;
    transport.user_transports.push_back(udp);
    rtps::Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    auto& builtin = qos.wire_protocol().builtin;
    builtin.initialPeersList.push_back(peer);
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(peer);
    qos.wire_protocol().default_unicast_locator_list = builtin.metatrafficUnicastLocatorList;
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
    type_.register_type(participant_);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Bare() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Bare(const Bare&) = delete;
  Bare& operator=(const Bare&) = delete;

  fdds::DataWriter* writer(const std::string& topic, bool reliable, int depth, bool sharing) {
    fdds::DataWriterQos q = publisher_->get_default_datawriter_qos();
    apply(q, reliable, depth, sharing);
    q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
    return publisher_->create_datawriter(this->topic(topic), q);
  }
  fdds::DataReader* reader(const std::string& topic, bool reliable, int depth, bool sharing,
                           Listener* listener) {
    fdds::DataReaderQos q = subscriber_->get_default_datareader_qos();
    apply(q, reliable, depth, sharing);
    return subscriber_->create_datareader(this->topic(topic), q, listener);
  }

 private:
  template <class Q>
  static void apply(Q& q, bool reliable, int depth, bool sharing) {
    q.reliability().kind =
        reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = depth;
    if (sharing) {
      q.data_sharing().automatic();
    } else {
      q.data_sharing().off();
    }
  }
  fdds::Topic* topic(const std::string& name) {
    return participant_->create_topic(name, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }

  fdds::TypeSupport type_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

bool matched(fdds::DataWriter* w) {
  fdds::PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count > 0;
}
bool matched(fdds::DataReader* r) {
  fdds::SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count > 0;
}

}  // namespace

void echo_probes(std::uint32_t domain, const std::string& in, const std::string& out,
                 double seconds) {
  fdds::DataWriter* writer = nullptr;  // set before the reader exists
  Listener echo([&writer](fdds::DataReader* r) {
    msg::Probe m;
    fdds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) writer->write(&m);
    }
  });
  Bare bare(domain, new msg::ProbePubSubType());  // destroyed before the listener
  writer = bare.writer(out, true, 10, true);
  bare.reader(in, true, 10, true, &echo);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

std::vector<double> probe_round_trips_us(std::uint32_t domain, const std::string& ping,
                                         const std::string& pong, int period_us, double seconds) {
  std::mutex mutex;
  std::vector<double> rtt_us;
  std::atomic<bool> measuring{false};
  Listener back([&](fdds::DataReader* r) {
    msg::Probe m;
    fdds::SampleInfo info;
    while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !measuring.load()) continue;
      const std::lock_guard lock(mutex);
      rtt_us.push_back(static_cast<double>(wall_now_ns() - m.sent_ns()) / 1e3);
    }
  });
  {
    Bare bare(domain, new msg::ProbePubSubType());
    auto* writer = bare.writer(ping, true, 10, true);
    auto* reader = bare.reader(pong, true, 10, true, &back);
    for (int i = 0; i < 1000 && !(matched(writer) && matched(reader)); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const auto start = Clock::now();
    auto next = start;
    std::uint64_t index = 0;
    while (Clock::now() - start < std::chrono::duration<double>(seconds + 1)) {
      measuring.store(Clock::now() - start > std::chrono::seconds(1));
      msg::Probe m;
      m.index(index++);
      m.sent_ns(wall_now_ns());
      writer->write(&m);
      next += std::chrono::microseconds(period_us);
      std::this_thread::sleep_until(next);
    }
    measuring.store(false);
  }
  const std::lock_guard lock(mutex);
  return rtt_us;
}

const char* frame_mode_name(FrameMode mode) {
  switch (mode) {
    case FrameMode::kWrite:
      return "write";
    case FrameMode::kLoan:
      return "loan";
    case FrameMode::kShmTransport:
      return "shm";
  }
  return "?";
}

FrameMode frame_mode(const std::string& name) {
  if (name == "loan") return FrameMode::kLoan;
  if (name == "shm") return FrameMode::kShmTransport;
  return FrameMode::kWrite;
}

FrameWrites write_frames(std::uint32_t domain, FrameMode mode, std::span<const std::uint8_t> camera,
                         double seconds) {
  FrameWrites out;
  if (camera.size() < kFrameBytes) return out;
  Bare bare(domain, new msg::ImageRgb8FullHdPubSubType());
  auto* writer = bare.writer("bench/frames", false, 2, mode != FrameMode::kShmTransport);
  for (int i = 0; i < 500 && !matched(writer); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto owned = std::make_unique<msg::ImageRgb8FullHd>();
  owned->width(1920);
  owned->height(1080);
  owned->step(1920 * 3);
  // Where the pixels start: a loan is filled bytewise (Fast DDS's loans are 4-byte aligned),
  // header part from `owned`, pixels straight from the camera buffer, one copy of the frame.
  const auto* base = reinterpret_cast<const char*>(owned.get());
  const auto pixels =
      static_cast<std::size_t>(reinterpret_cast<const char*>(owned->data().data()) - base);
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    const auto t0 = Clock::now();
    owned->header().seq(out.written);
    owned->header().stamp_ns(wall_now_ns());
    if (mode == FrameMode::kLoan) {
      void* loaned = nullptr;
      if (writer->loan_sample(loaned) != ReturnCode_t::RETCODE_OK) continue;
      auto* target = static_cast<char*>(loaned);
      std::memcpy(target, base, pixels);
      std::memcpy(target + pixels, camera.data(), kFrameBytes);
      writer->write(loaned);
    } else {
      std::memcpy(owned->data().data(), camera.data(), kFrameBytes);
      writer->write(owned.get());
    }
    out.write_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    ++out.written;
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // let the reader keep up
  }
  out.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

void take_frames(std::uint32_t domain, FrameMode mode, double seconds,
                 const std::function<void(std::int64_t, std::uint8_t)>& on_frame) {
  auto sample = std::make_unique<msg::ImageRgb8FullHd>();
  Listener count([&](fdds::DataReader* r) {
    fdds::SampleInfo info;
    while (r->take_next_sample(sample.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_frame(sample->header().stamp_ns(), sample->data()[kFrameBytes / 2]);
    }
  });
  Bare bare(domain, new msg::ImageRgb8FullHdPubSubType());
  bare.reader("bench/frames", false, 2, mode != FrameMode::kShmTransport, &count);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

}  // namespace ptg::dds::reference
