// What ptgraph calls things on the DDS wire, for the runtime that writes them and the spy that
// reads them: topic names, and the identity each participant announces in its USER_DATA QoS.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ptg::graph {

// The DDS topic of a graph topic: "ptg/GRAPH/TOPIC" for a topic that may cross hosts, and
// "ptg/GRAPH/HOST/TOPIC" for a host-local one (a forbidden type), so that two rigs on one
// network, or two hosts with a camera of the same name, never cross-talk.
std::string dds_topic_name(const std::string& graph, const std::string& topic,
                           const std::string& host_if_local = {});

// The runtime's own topics, apart from every graph topic ("ptg/..."): each host's 1 Hz
// HostStatus and its heartbeats.
std::string status_topic_name(const std::string& graph);     // "ptgraph/GRAPH/status"
std::string heartbeat_topic_name(const std::string& graph);  // "ptgraph/GRAPH/heartbeat"

// A participant's role in a rig: a host's LAN participant, its participant for heavy topics
// that never leave the machine, `ptgraph status`, the spy.
enum class ParticipantRole { kHost, kLocal, kStatus, kSpy };

struct ParticipantIdentity {
  std::string graph;
  std::string host;  // empty for status and spy
  std::uint32_t pid = 0;
  ParticipantRole role = ParticipantRole::kHost;
};

// "ptgraph graph=G host=H pid=P role=host": graph and host names never hold spaces.
std::string participant_user_data(const ParticipantIdentity& identity);
// nullopt for user data that is not ptgraph's (another program's participant).
std::optional<ParticipantIdentity> parse_participant_user_data(std::string_view text);
std::string_view role_name(ParticipantRole role);

}  // namespace ptg::graph
