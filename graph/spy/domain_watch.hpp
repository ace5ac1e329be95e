// The spy's DDS side, on Cyclone DDS's C API: an independent implementation watching the rig
// that Fast DDS runs. Its topics are made with the idlc topic descriptors of the catalog (so
// Cyclone checks type names and keys, and refuses what does not decode as the type); samples
// are taken as the CDR bytes that crossed the wire and decoded with the catalog's decoder.
// Nothing here runs on a thread of its own: poll() and take() do the work of the caller.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph/spy/rig_view.hpp"

namespace ptg::spy {

class SpyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WatchConfig {
  std::uint32_t domain = 0;
  std::vector<std::string> interfaces;  // IPv4 addresses; empty: Cyclone's choice
  std::vector<std::string> peers;       // unicast discovery peers; empty: multicast
  std::string user_data;                // the spy's identity (graph::participant_user_data)
};

struct RawSample {
  std::vector<std::byte> cdr;  // with its 4-byte encapsulation header
  std::int64_t source_ns = 0;  // the writer's clock when written
  Guid writer{};               // the writing endpoint (zero when Cyclone does not say)
};

class TopicReader;

class DomainWatch {
 public:
  explicit DomainWatch(const WatchConfig& config);  // throws SpyError
  ~DomainWatch();
  DomainWatch(const DomainWatch&) = delete;
  DomainWatch& operator=(const DomainWatch&) = delete;

  // Reads the runtime's status and heartbeat topics of this graph from now on. poll() follows
  // every graph it sees in participants' USER_DATA by itself.
  void follow_graph(const std::string& graph);
  // Takes what discovery, heartbeats and status brought since the last call into `view`.
  void poll(RigView& view, std::int64_t now_ns);
  // Samples of the runtime topics that did not decode as their type.
  std::uint64_t malformed() const;
  const Guid& self() const;

  // A reader of `topic` with the catalog type `type_name` ("ptg::msg::Detections") and QoS
  // `qos` (reliability, durability and depth are used). Throws SpyError for a type that is not
  // in the catalog.
  std::unique_ptr<TopicReader> open_reader(const std::string& topic, const std::string& type_name,
                                           const QosSummary& qos);
  // A reader of a topic whose type is not in the catalog, built from the type information a
  // writer announces (XTypes; Cyclone DDS announces it, Fast DDS only for types registered
  // with a TypeObject): its samples' bytes, undecoded. Throws SpyError saying why not.
  std::unique_ptr<TopicReader> open_foreign_reader(const std::string& topic, const QosSummary& qos);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

class TopicReader {
 public:
  ~TopicReader();
  TopicReader(const TopicReader&) = delete;
  TopicReader& operator=(const TopicReader&) = delete;
  // Waits up to `timeout` for data; then takes at most `max` samples.
  std::vector<RawSample> take(std::size_t max, std::chrono::milliseconds timeout);
  std::size_t matched_writers() const;

 private:
  friend class DomainWatch;
  TopicReader(std::int32_t reader, std::int32_t waitset);
  std::int32_t reader_;
  std::int32_t waitset_;
};

}  // namespace ptg::spy
