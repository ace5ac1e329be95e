#include "graph/model/wire_names.hpp"

#include <array>
#include <charconv>
#include <utility>

namespace ptg::graph {

namespace {

constexpr std::string_view kUserDataTag = "ptgraph";

constexpr std::array<std::pair<ParticipantRole, std::string_view>, 4> kRoles{{
    {ParticipantRole::kHost, "host"},
    {ParticipantRole::kLocal, "local"},
    {ParticipantRole::kStatus, "status"},
    {ParticipantRole::kSpy, "spy"},
}};

}  // namespace

std::string dds_topic_name(const std::string& graph, const std::string& topic,
                           const std::string& host_if_local) {
  std::string name = "ptg/" + graph + "/";
  if (!host_if_local.empty()) name += host_if_local + "/";
  return name + topic;
}

std::string status_topic_name(const std::string& graph) {
  return "ptgraph/" + graph + "/status";
}
std::string heartbeat_topic_name(const std::string& graph) {
  return "ptgraph/" + graph + "/heartbeat";
}

std::string_view role_name(ParticipantRole role) {
  for (const auto& [r, name] : kRoles) {
    if (r == role) return name;
  }
  return "host";
}

std::string participant_user_data(const ParticipantIdentity& identity) {
  std::string text(kUserDataTag);
  text += " graph=" + identity.graph;
  if (!identity.host.empty()) text += " host=" + identity.host;
  text += " pid=" + std::to_string(identity.pid);
  text += " role=" + std::string(role_name(identity.role));
  return text;
}

std::optional<ParticipantIdentity> parse_participant_user_data(std::string_view text) {
  if (!text.starts_with(kUserDataTag)) return std::nullopt;
  text.remove_prefix(kUserDataTag.size());
  if (!text.empty() && text.front() != ' ') return std::nullopt;
  ParticipantIdentity identity;
  bool has_graph = false;
  while (!text.empty()) {
    while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
    const auto end = text.find(' ');
    const std::string_view field = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end);
    const auto eq = field.find('=');
    if (field.empty()) break;
    if (eq == std::string_view::npos) return std::nullopt;
    const std::string_view key = field.substr(0, eq);
    const std::string_view value = field.substr(eq + 1);
    if (key == "graph") {
      identity.graph = value;
      has_graph = !value.empty();
    } else if (key == "host") {
      identity.host = value;
    } else if (key == "pid") {
      const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), identity.pid);
      if (ec != std::errc() || p != value.data() + value.size()) return std::nullopt;
    } else if (key == "role") {
      bool known = false;
      for (const auto& [r, name] : kRoles) {
        if (name == value) {
          identity.role = r;
          known = true;
        }
      }
      if (!known) return std::nullopt;
    }  // other keys: a later version's, ignored
  }
  if (!has_graph) return std::nullopt;
  return identity;
}

}  // namespace ptg::graph
