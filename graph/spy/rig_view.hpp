// What a spy knows of a running rig, from discovery (participants, writers, readers and their
// QoS), the runtime's heartbeats and its 1 Hz HostStatus: plain data, no DDS. The Cyclone layer
// (domain_watch.hpp) fills it; the reports (reports.hpp) read it. Times are the spy's wall clock.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graph/model/wire_names.hpp"
#include "idl/fastdds/system.h"

namespace ptg::spy {

using Guid = std::array<std::uint8_t, 16>;
std::string guid_prefix_hex(const Guid& guid);  // the participant part, 24 hex digits
std::string guid_hex(const Guid& guid);         // all 32

// The QoS policies that decide whether a reader matches a writer (DDS 1.4, 2.2.3 "RxO").
struct QosSummary {
  enum class Durability { kVolatile, kTransientLocal, kTransient, kPersistent };
  enum class Liveliness { kAutomatic, kManualByParticipant, kManualByTopic };
  bool reliable = false;
  Durability durability = Durability::kVolatile;
  bool keep_all = false;
  std::int32_t depth = 1;
  std::int64_t deadline_ns = -1;  // -1: infinite
  bool exclusive_ownership = false;
  Liveliness liveliness = Liveliness::kAutomatic;
  std::int64_t lease_ns = -1;  // -1: infinite
  std::vector<std::string> partitions;
  std::vector<std::int16_t> representations;  // 0 XCDR1, 2 XCDR2; empty: XCDR1

  // "reliable, transient-local, keep-last 1"
  std::string describe() const;
};

// Why a reader does not match a writer: the first policy that refuses, named with both sides'
// values ("reliability: the reader asks reliable, the writer offers best-effort"); nullopt when
// they match. Types must be equal by name (the catalog has no type evolution).
std::optional<std::string> incompatibility(const std::string& writer_type, const QosSummary& w,
                                           const std::string& reader_type, const QosSummary& r);

struct ParticipantInfo {
  Guid guid{};
  std::optional<graph::ParticipantIdentity> ptgraph;  // from its USER_DATA
  // What Cyclone DDS participants announce of themselves (properties __Hostname, __Pid,
  // __ProcessName, __NetworkAddresses); a ptgraph host's come from its status instead.
  std::string hostname;
  std::string process;
  std::string addresses;
  std::uint32_t pid = 0;
  std::int64_t first_seen_ns = 0;
  std::int64_t last_seen_ns = 0;
  bool alive = true;
  std::int64_t lost_since_ns = 0;
  std::uint32_t returns = 0;
  bool is_self = false;  // the spy's own participant

  // "ptgraph (Fast DDS)", "Fast DDS", "Cyclone DDS", "RTI Connext DDS", ... from the GUID's
  // vendor bytes and what the participant says of itself.
  std::string vendor() const;
};

struct EndpointInfo {
  Guid guid{};
  Guid participant{};
  bool writer = false;
  std::string topic;
  std::string type;
  QosSummary qos;
};

// A host of a ptgraph graph as its own runtime reports it.
struct HostRecord {
  std::string graph;
  std::string host;
  std::optional<msg::HostStatus> status;
  std::int64_t status_received_ns = 0;
  std::int64_t heartbeat_received_ns = 0;
  std::uint32_t heartbeat_pid = 0;
  std::string heartbeat_machine;
  std::int64_t heartbeat_started_ns = 0;
  bool joining = false;
  std::size_t status_bytes = 0;  // on the wire (CDR), of the last of each
  std::size_t heartbeat_bytes = 0;
  // Lost: no heartbeat for longer than the spy's lost_after; returned: heard again after that.
  bool lost = false;
  std::int64_t lost_since_ns = 0;
  std::int64_t returned_at_ns = 0;
  std::uint32_t returns = 0;
};

class RigView {
 public:
  explicit RigView(std::int64_t lost_after_ns = 1'500'000'000) : lost_after_ns_(lost_after_ns) {}

  void participant_seen(ParticipantInfo info, std::int64_t now_ns);
  void participant_gone(const Guid& guid, std::int64_t now_ns);
  void endpoint_seen(EndpointInfo info);
  void endpoint_gone(const Guid& guid);
  // `graph`: the graph whose heartbeat topic carried it.
  void heartbeat_received(const std::string& graph, const msg::Heartbeat& heartbeat,
                          std::int64_t now_ns);
  void status_received(const msg::HostStatus& status, std::int64_t now_ns);
  // Marks hosts silent for longer than lost_after as lost (call before reading the view).
  void advance(std::int64_t now_ns);

  const std::map<Guid, ParticipantInfo>& participants() const { return participants_; }
  const std::map<Guid, EndpointInfo>& endpoints() const { return endpoints_; }
  // By (graph, host).
  const std::map<std::pair<std::string, std::string>, HostRecord>& hosts() const { return hosts_; }
  std::int64_t lost_after_ns() const { return lost_after_ns_; }

  // The ptgraph host a participant belongs to (its USER_DATA, or a status naming its GUID).
  const HostRecord* host_of(const ParticipantInfo& p) const;
  const ParticipantInfo* participant(const Guid& guid) const;
  // The graphs whose participants have been seen (from USER_DATA).
  std::vector<std::string> graphs() const;

 private:
  std::int64_t lost_after_ns_;
  std::map<Guid, ParticipantInfo> participants_;
  std::map<Guid, EndpointInfo> endpoints_;
  std::map<std::pair<std::string, std::string>, HostRecord> hosts_;
};

}  // namespace ptg::spy
