// The one place ptgraph creates DDS entities (Fast DDS). Components never see this: the runtime
// binds their ports to Writer/Reader objects made here.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "idl/msgs/bounds.hpp"
#include "idl/msgs/traits.hpp"
#include "idl/pubsub_traits.hpp"

namespace ptg::dds {

// Where a participant's traffic may go. kHost never opens a socket that can leave the machine
// (shared memory only); kLan adds UDPv4 on the configured interfaces.
enum class Reach { kHost, kLan };

struct ParticipantConfig {
  std::uint32_t domain = 0;
  std::string name = "ptgraph";
  Reach reach = Reach::kLan;
  // kLan: IPv4 addresses of the interfaces to use; empty uses every interface.
  std::vector<std::string> interfaces;
  // kLan: unicast discovery peers (IPv4 addresses); empty uses multicast discovery.
  std::vector<std::string> peers;
  // kLan with peers: how many participants per peer address discovery probes. Fast DDS numbers
  // participants per process from 0 and only probes ids below this (its default is 4).
  std::uint32_t participants_per_peer = 32;
  // Socket buffers: large samples from Cyclone peers need at least 4 MiB (DEPENDENCIES.md).
  std::uint32_t socket_buffer_bytes = 4U << 20U;
  // kLan: message types (short names, "Image") this participant refuses to write or read, so
  // that heavy data cannot leave its host even when the graph was never validated.
  std::vector<std::string> forbidden_types;
  std::string host;  // this participant's host, for the refusal's message
  // The participant's USER_DATA QoS, sent with its discovery announcements: the runtime puts
  // its identity there ("ptgraph graph=G host=H pid=P"), so that a spy names the host of every
  // participant from discovery alone.
  std::string user_data;
};

// Loopback only, unicast discovery: for tests and the self-check, which must not send anything
// to the machine's other interfaces.
ParticipantConfig loopback_config(std::uint32_t domain, std::string name);

struct TopicQos {
  bool reliable = true;
  std::int32_t depth = 10;       // KEEP_LAST depth of writer and reader history
  bool transient_local = false;  // late joiners get the last `depth` samples
};

struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;  // writer's clock at write()
  std::int64_t reception_timestamp_ns = 0;
  // Written by this participant itself (DDS delivers a participant's own samples to its
  // readers; the runtime has already delivered those in process).
  bool from_this_participant = false;
};

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Participant;

namespace detail {

// Samples a participant's readers refused: bytes that do not decode as their type, or decode
// to a value over a bound of the IDL (Fast CDR checks neither on reading). Counted, and told
// once per type.
struct MalformedCounter {
  std::atomic<std::uint64_t> count{0};
  std::string participant;
  std::mutex mutex;
  std::vector<std::string> types_told;
};
void report_malformed(MalformedCounter& counter, const std::string& type, const std::string& why);

// The generated type support, refusing and counting malformed samples instead of handing them on.
template <class T, class Base>
class CheckedPubSubType final : public Base {
 public:
  explicit CheckedPubSubType(std::shared_ptr<MalformedCounter> counter)
      : counter_(std::move(counter)) {}
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = Base::deserialize(payload, data);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) {
      report_malformed(*counter_, Base::getName(), "it does not decode");
      return false;
    }
    if (auto error = msgs::bound_violation(*static_cast<const T*>(data))) {
      report_malformed(*counter_, Base::getName(), "field " + *error);
      return false;
    }
    return true;
  }

 private:
  std::shared_ptr<MalformedCounter> counter_;
};

// The type-erased entities under Writer<T> and Reader<T>.
struct TypeHandle {
  std::string_view name;
  // Copies a sample of the type into a loaned sample (used for plain types only).
  void (*assign)(void* dst, const void* src) = nullptr;
  std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>(
      std::shared_ptr<MalformedCounter>)>
      make_pubsub_type;
};

class UntypedWriter {
 public:
  virtual ~UntypedWriter() = default;
  virtual bool write(const void* sample) = 0;
  virtual std::size_t matched_readers() const = 0;
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
};

class UntypedReader {
 public:
  virtual ~UntypedReader() = default;
  virtual std::size_t matched_writers() const = 0;
  virtual std::size_t callback_errors() const = 0;
};

using UntypedCallback = std::function<void(const void* sample, const SampleMeta&)>;

template <class T>
TypeHandle type_handle() {
  return {msgs::type_name<T>(),
          // Bytewise: a loaned sample of a plain type is its object representation, and Fast
          // DDS hands out loans aligned to 4 bytes only (UBSan flags a typed copy there).
          [](void* dst, const void* src) { std::memcpy(dst, src, sizeof(T)); },
          [](std::shared_ptr<MalformedCounter> counter)
              -> std::unique_ptr<eprosima::fastdds::dds::TopicDataType> {
            return std::make_unique<
                CheckedPubSubType<T, typename msgs::reflect::PubSubTypeOf<T>::type>>(
                std::move(counter));
          }};
}

}  // namespace detail

template <msgs::Reflected T>
class Writer {
 public:
  // false when DDS refused the sample (e.g. history full of unacknowledged samples).
  // Throws std::invalid_argument when a bounded sequence is over its bound.
  bool write(const T& sample) {
    if (auto error = msgs::bound_violation(sample)) {
      throw std::invalid_argument(std::string(msgs::type_name<T>()) + "." + *error);
    }
    return impl_->write(&sample);
  }
  std::size_t matched_readers() const { return impl_->matched_readers(); }
  // Reliable topics: true once every matched reader acknowledged every sample written.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return impl_->wait_for_acknowledgments(timeout);
  }

 private:
  friend class Participant;
  explicit Writer(std::unique_ptr<detail::UntypedWriter> impl) : impl_(std::move(impl)) {}
  std::unique_ptr<detail::UntypedWriter> impl_;
};

template <msgs::Reflected T>
class Reader {
 public:
  std::size_t matched_writers() const { return impl_->matched_writers(); }
  // Samples whose handler threw; the reader goes on with the next sample.
  std::size_t callback_errors() const { return impl_->callback_errors(); }

 private:
  friend class Participant;
  explicit Reader(std::unique_ptr<detail::UntypedReader> impl) : impl_(std::move(impl)) {}
  std::unique_ptr<detail::UntypedReader> impl_;
};

// One DDS domain participant. Writers and readers keep it alive: they may outlive this object.
class Participant {
 public:
  explicit Participant(const ParticipantConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Throws DdsError for a forbidden type on a participant that reaches the LAN.
  template <msgs::Reflected T>
  Writer<T> make_writer(const std::string& topic, const TopicQos& qos = {}) {
    return Writer<T>(make_untyped_writer(detail::type_handle<T>(), topic, qos));
  }

  // `on_sample` runs on a DDS thread, one sample at a time per reader.
  template <msgs::Reflected T>
  Reader<T> make_reader(const std::string& topic, const TopicQos& qos,
                        std::function<void(const T&, const SampleMeta&)> on_sample) {
    auto callback = [f = std::move(on_sample)](const void* s, const SampleMeta& meta) {
      f(*static_cast<const T*>(s), meta);
    };
    return Reader<T>(
        make_untyped_reader(detail::type_handle<T>(), topic, qos, std::make_shared<T>(), callback));
  }

  const ParticipantConfig& config() const;
  // The participant's GUID prefix, 24 hex digits: what discovery calls it on the wire.
  std::string guid_prefix() const;
  // Samples refused by this participant's readers because they were malformed.
  std::uint64_t malformed_samples() const;

  struct Impl;  // the Fast DDS entities; opaque outside participant.cpp

 private:
  std::unique_ptr<detail::UntypedWriter> make_untyped_writer(const detail::TypeHandle& type,
                                                             const std::string& topic,
                                                             const TopicQos& qos);
  std::unique_ptr<detail::UntypedReader> make_untyped_reader(const detail::TypeHandle& type,
                                                             const std::string& topic,
                                                             const TopicQos& qos,
                                                             std::shared_ptr<void> sample,
                                                             detail::UntypedCallback callback);

  std::shared_ptr<Impl> impl_;
};

}  // namespace ptg::dds
