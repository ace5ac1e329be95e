#include "graph/dds/participant.hpp"

#include <algorithm>
#include <atomic>
#include <iostream>
#include <map>
#include <mutex>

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
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace ptg::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

constexpr std::uint32_t kHeartbeatPeriodNs = 100'000'000;

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 +
         static_cast<std::int64_t>(t.nanosec());
}

fdds::DomainParticipantQos participant_qos(const ParticipantConfig& config) {
  fdds::DomainParticipantQos qos;
  qos.name(config.name);
  if (!config.user_data.empty()) {
    qos.user_data().data_vec(
        std::vector<rtps::octet>(config.user_data.begin(), config.user_data.end()));
  }
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.send_socket_buffer_size = config.socket_buffer_bytes;
  transport.listen_socket_buffer_size = config.socket_buffer_bytes;
  transport.user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  if (config.reach == Reach::kLan) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = config.socket_buffer_bytes;
    udp->receiveBufferSize = config.socket_buffer_bytes;
    for (const auto& address : config.interfaces) udp->interfaceWhiteList.push_back(address);
    udp->maxInitialPeersRange = config.participants_per_peer;
    transport.user_transports.push_back(udp);
    auto& builtin = qos.wire_protocol().builtin;
    for (const auto& peer : config.peers) {
      rtps::Locator_t locator;
      locator.kind = LOCATOR_KIND_UDPv4;
      if (!rtps::IPLocator::setIPv4(locator, peer)) {
        throw DdsError("participant '" + config.name + "': peer '" + peer +
                       "' is not an IPv4 address");
      }
      builtin.initialPeersList.push_back(locator);
    }
    if (!config.peers.empty()) {
      // Unicast discovery only: metatraffic on the whitelisted unicast addresses.
      builtin.metatrafficMulticastLocatorList.clear();
      for (const auto& address : config.interfaces) {
        rtps::Locator_t locator;
        locator.kind = LOCATOR_KIND_UDPv4;
        rtps::IPLocator::setIPv4(locator, address);
        builtin.metatrafficUnicastLocatorList.push_back(locator);
      }
      qos.wire_protocol().default_unicast_locator_list = builtin.metatrafficUnicastLocatorList;
    }
  }
  return qos;
}

}  // namespace

ParticipantConfig loopback_config(std::uint32_t domain, std::string name) {
  ParticipantConfig config;
  config.domain = domain;
  config.name = std::move(name);
  config.reach = Reach::kLan;
  config.interfaces = {"127.0.0.1"};
  config.peers = {"127.0.0.1"};
  return config;
}

struct Participant::Impl {
  explicit Impl(const ParticipantConfig& c) : config(c) {
    malformed->participant = config.name;
    participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
        config.domain, participant_qos(config));
    if (participant == nullptr) {
      throw DdsError("cannot create DDS participant '" + config.name + "' on domain " +
                     std::to_string(config.domain) + " (see the Fast DDS log above)");
    }
    publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher == nullptr || subscriber == nullptr) {
      throw DdsError("participant '" + config.name + "': cannot create publisher/subscriber");
    }
  }
  ~Impl() {
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // Topics are shared by every writer and reader of this participant with the same name; a
  // second type on one name is refused, and so is a forbidden type where the LAN is reachable.
  fdds::Topic* topic(const detail::TypeHandle& type, const std::string& name) {
    if (config.reach == Reach::kLan) {
      const std::string short_name(msgs::short_type_name(type.name));
      for (const auto& forbidden : config.forbidden_types) {
        if (forbidden != short_name) continue;
        throw DdsError("refusing " + short_name + " on topic '" + name + "': participant '" +
                       config.name + "'" + (config.host.empty() ? "" : " of host " + config.host) +
                       " reaches the LAN, and " + short_name +
                       " may not leave its host (lan.forbid); read it on the writer's host");
      }
    }
    std::lock_guard lock(mutex);
    if (auto it = topics.find(name); it != topics.end()) {
      if (it->second->get_type_name() != type.name) {
        throw DdsError("topic '" + name + "' already has type " + it->second->get_type_name() +
                       ", cannot also carry " + std::string(type.name));
      }
      return it->second;
    }
    const std::string type_name(type.name);
    if (!types.contains(type_name)) {
      fdds::TypeSupport support(type.make_pubsub_type(malformed).release());
      if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("cannot register type " + type_name);
      }
      types.emplace(type_name, support);
    }
    auto* t = participant->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw DdsError("cannot create topic '" + name + "' of type " + type_name);
    topics.emplace(name, t);
    return t;
  }

  ParticipantConfig config;
  std::shared_ptr<detail::MalformedCounter> malformed =
      std::make_shared<detail::MalformedCounter>();
  fdds::DomainParticipant* participant = nullptr;  // owned by the factory, deleted in ~Impl
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::mutex mutex;
  std::map<std::string, fdds::TypeSupport> types;
  std::map<std::string, fdds::Topic*> topics;
};

namespace {

template <class Q>
void apply(const TopicQos& in, Q& qos) {
  qos.reliability().kind =
      in.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      in.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = in.depth;
}

// Plain types (fixed-size, e.g. the FullHD image variants) are written through a loaned sample
// of the writer's own pool: one copy into shared memory and no serialisation, the fastest of
// the three ways measured by ptg_bench_runtime (graph/README.md). Readers take a copy: a loaned
// read would save nothing, because the runtime copies each sample into a shared message that
// must outlive the loan, and the loans come 4-byte aligned (a typed read there is undefined).
class FastWriter final : public detail::UntypedWriter {
 public:
  FastWriter(std::shared_ptr<Participant::Impl> owner, fdds::DataWriter* writer,
             void (*assign)(void*, const void*))
      : owner_(std::move(owner)),
        writer_(writer),
        assign_(writer->get_type()->is_plain() ? assign : nullptr) {}
  ~FastWriter() override { owner_->publisher->delete_datawriter(writer_); }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;

  bool write(const void* sample) override {
    if (assign_ != nullptr) {
      void* loaned = nullptr;
      if (writer_->loan_sample(loaned) == ReturnCode_t::RETCODE_OK) {
        assign_(loaned, sample);
        if (writer_->write(loaned)) return true;
        writer_->discard_loan(loaned);
        return false;
      }
    }
    // Fast DDS takes a non-const pointer but does not modify the sample.
    return writer_->write(const_cast<void*>(sample));
  }
  std::size_t matched_readers() const override {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto s = timeout.count() / 1000;
    const auto ns = (timeout.count() % 1000) * 1'000'000;
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(s), static_cast<std::uint32_t>(ns))) ==
           ReturnCode_t::RETCODE_OK;
  }

 private:
  std::shared_ptr<Participant::Impl> owner_;
  fdds::DataWriter* writer_;
  void (*assign_)(void*, const void*);
};

class FastReader final : public detail::UntypedReader, public fdds::DataReaderListener {
 public:
  FastReader(std::shared_ptr<Participant::Impl> owner, std::shared_ptr<void> sample,
             detail::UntypedCallback callback)
      : owner_(std::move(owner)), sample_(std::move(sample)), callback_(std::move(callback)) {}
  ~FastReader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      owner_->subscriber->delete_datareader(reader_);
    }
  }
  FastReader(const FastReader&) = delete;
  FastReader& operator=(const FastReader&) = delete;

  void attach(fdds::DataReader* reader) { reader_ = reader; }

  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard lock(take_mutex_);
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      deliver(reader, sample_.get(), info);
    }
  }
  std::size_t callback_errors() const override { return callback_errors_.load(); }

  std::size_t matched_writers() const override {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  void deliver(fdds::DataReader* reader, const void* sample, const fdds::SampleInfo& info) {
    // An exception must not unwind into Fast DDS's receive thread: count it, tell once.
    try {
      const bool own =
          info.sample_identity.writer_guid().guidPrefix == owner_->participant->guid().guidPrefix;
      callback_(sample,
                SampleMeta{to_ns(info.source_timestamp), to_ns(info.reception_timestamp), own});
    } catch (const std::exception& e) {
      if (callback_errors_++ == 0) {
        std::cerr << "ptgraph: reader on topic '" << reader->get_topicdescription()->get_name()
                  << "': sample handler failed: " << e.what()
                  << " (further failures are only counted)\n";
      }
    }
  }

  std::shared_ptr<Participant::Impl> owner_;
  fdds::DataReader* reader_ = nullptr;
  std::mutex take_mutex_;  // one sample at a time per reader, whatever thread delivers
  std::atomic<std::size_t> callback_errors_{0};
  std::shared_ptr<void> sample_;
  detail::UntypedCallback callback_;
};

}  // namespace

Participant::Participant(const ParticipantConfig& config) : impl_(std::make_shared<Impl>(config)) {}

Participant::~Participant() = default;

const ParticipantConfig& Participant::config() const {
  return impl_->config;
}

std::string Participant::guid_prefix() const {
  const auto& prefix = impl_->participant->guid().guidPrefix;
  std::string hex;
  constexpr const char* kDigits = "0123456789abcdef";
  for (const auto b : prefix.value) {
    hex += kDigits[(b >> 4U) & 0xFU];
    hex += kDigits[b & 0xFU];
  }
  return hex;
}

std::uint64_t Participant::malformed_samples() const {
  return impl_->malformed->count.load();
}

void detail::report_malformed(MalformedCounter& counter, const std::string& type,
                              const std::string& why) {
  counter.count.fetch_add(1);
  const std::lock_guard lock(counter.mutex);
  if (std::find(counter.types_told.begin(), counter.types_told.end(), type) !=
      counter.types_told.end()) {
    return;
  }
  counter.types_told.push_back(type);
  std::cerr << "ptgraph: participant '" << counter.participant << "' refused a malformed " << type
            << " sample: " << why << " (further ones are only counted)\n";
}

std::unique_ptr<detail::UntypedWriter> Participant::make_untyped_writer(
    const detail::TypeHandle& type, const std::string& topic, const TopicQos& qos) {
  auto* t = impl_->topic(type, topic);
  fdds::DataWriterQos wqos = impl_->publisher->get_default_datawriter_qos();
  apply(qos, wqos);
  // Fast DDS heartbeats every 3 s by default: a lost sample, or the last acknowledgement, would
  // wait that long. At 30 fps a repair should come within a few frames.
  wqos.reliable_writer_qos().times.heartbeatPeriod =
      eprosima::fastrtps::Duration_t(0, kHeartbeatPeriodNs);
  auto* writer = impl_->publisher->create_datawriter(t, wqos);
  if (writer == nullptr) {
    throw DdsError("cannot create writer on topic '" + topic + "' (" + std::string(type.name) +
                   ")");
  }
  return std::make_unique<FastWriter>(impl_, writer, type.assign);
}

std::unique_ptr<detail::UntypedReader> Participant::make_untyped_reader(
    const detail::TypeHandle& type, const std::string& topic, const TopicQos& qos,
    std::shared_ptr<void> sample, detail::UntypedCallback callback) {
  auto* t = impl_->topic(type, topic);
  fdds::DataReaderQos rqos = impl_->subscriber->get_default_datareader_qos();
  apply(qos, rqos);
  auto reader = std::make_unique<FastReader>(impl_, std::move(sample), std::move(callback));
  auto* r = impl_->subscriber->create_datareader(t, rqos, reader.get());
  if (r == nullptr) {
    throw DdsError("cannot create reader on topic '" + topic + "' (" + std::string(type.name) +
                   ")");
  }
  reader->attach(r);
  return reader;
}

}  // namespace ptg::dds
