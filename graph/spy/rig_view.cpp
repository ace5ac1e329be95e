#include "graph/spy/rig_view.hpp"

#include <algorithm>
#include <set>

#include "idl/msgs/serialize.hpp"

namespace ptg::spy {

namespace {

std::string hex_bytes(const std::uint8_t* data, std::size_t n) {
  constexpr const char* kDigits = "0123456789abcdef";
  std::string hex;
  for (std::size_t i = 0; i < n; ++i) {
    hex += kDigits[data[i] >> 4U];
    hex += kDigits[data[i] & 0xFU];
  }
  return hex;
}

const char* durability_name(QosSummary::Durability d) {
  switch (d) {
    case QosSummary::Durability::kVolatile:
      return "volatile";
    case QosSummary::Durability::kTransientLocal:
      return "transient-local";
    case QosSummary::Durability::kTransient:
      return "transient";
    case QosSummary::Durability::kPersistent:
      return "persistent";
  }
  return "volatile";
}

const char* liveliness_name(QosSummary::Liveliness l) {
  switch (l) {
    case QosSummary::Liveliness::kAutomatic:
      return "automatic";
    case QosSummary::Liveliness::kManualByParticipant:
      return "manual-by-participant";
    case QosSummary::Liveliness::kManualByTopic:
      return "manual-by-topic";
  }
  return "automatic";
}

std::string duration_text(std::int64_t ns) {
  if (ns < 0) return "infinite";
  return std::to_string(static_cast<double>(ns) / 1e6) + " ms";
}

bool partitions_meet(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  // No partition is the default partition "".
  const std::vector<std::string> none{""};
  const auto& x = a.empty() ? none : a;
  const auto& y = b.empty() ? none : b;
  return std::any_of(x.begin(), x.end(), [&](const std::string& p) {
    return std::find(y.begin(), y.end(), p) != y.end();
  });
}

}  // namespace

std::string guid_prefix_hex(const Guid& guid) {
  return hex_bytes(guid.data(), 12);
}
std::string guid_hex(const Guid& guid) {
  return hex_bytes(guid.data(), guid.size());
}

std::string QosSummary::describe() const {
  std::string s = reliable ? "reliable" : "best-effort";
  s += ", ";
  s += durability_name(durability);
  s += keep_all ? ", keep-all" : ", keep-last " + std::to_string(depth);
  if (deadline_ns >= 0) s += ", deadline " + duration_text(deadline_ns);
  if (exclusive_ownership) s += ", exclusive";
  if (!partitions.empty()) {
    s += ", partitions";
    for (const auto& p : partitions) s += " '" + p + "'";
  }
  return s;
}

std::optional<std::string> incompatibility(const std::string& writer_type, const QosSummary& w,
                                           const std::string& reader_type, const QosSummary& r) {
  if (writer_type != reader_type) {
    return "type: the reader's is " + reader_type + ", the writer's " + writer_type;
  }
  if (r.reliable && !w.reliable) {
    return std::string("reliability: the reader asks reliable, the writer offers best-effort");
  }
  if (static_cast<int>(r.durability) > static_cast<int>(w.durability)) {
    return std::string("durability: the reader asks ") + durability_name(r.durability) +
           ", the writer offers " + durability_name(w.durability);
  }
  const auto longer = [](std::int64_t a, std::int64_t b) {  // a > b, -1 being infinite
    if (a < 0) return b >= 0;
    return b >= 0 && a > b;
  };
  if (longer(w.deadline_ns, r.deadline_ns)) {
    return "deadline: the reader asks " + duration_text(r.deadline_ns) + ", the writer offers " +
           duration_text(w.deadline_ns);
  }
  if (w.exclusive_ownership != r.exclusive_ownership) {
    return std::string("ownership: the reader's is ") +
           (r.exclusive_ownership ? "exclusive" : "shared") + ", the writer's " +
           (w.exclusive_ownership ? "exclusive" : "shared");
  }
  if (static_cast<int>(r.liveliness) > static_cast<int>(w.liveliness) ||
      longer(w.lease_ns, r.lease_ns)) {
    return std::string("liveliness: the reader asks ") + liveliness_name(r.liveliness) + " " +
           duration_text(r.lease_ns) + ", the writer offers " + liveliness_name(w.liveliness) +
           " " + duration_text(w.lease_ns);
  }
  if (!partitions_meet(w.partitions, r.partitions)) {
    return std::string("partition: none in common");
  }
  const std::vector<std::int16_t> xcdr1{0};
  const auto& wr = w.representations.empty() ? xcdr1 : w.representations;
  const auto& rr = r.representations.empty() ? xcdr1 : r.representations;
  // The writer uses its first representation; the reader must accept it.
  if (std::find(rr.begin(), rr.end(), wr.front()) == rr.end()) {
    return "data representation: the writer writes XCDR" + std::to_string(wr.front() == 2 ? 2 : 1) +
           ", the reader does not accept it";
  }
  return std::nullopt;
}

std::string ParticipantInfo::vendor() const {
  const std::uint16_t id = static_cast<std::uint16_t>((guid[0] << 8U) | guid[1]);
  std::string v;
  switch (id) {
    case 0x0101:
      v = "RTI Connext DDS";
      break;
    case 0x0102:
    case 0x010a:
      v = "OpenSplice";
      break;
    case 0x0103:
      v = "OpenDDS";
      break;
    case 0x010f:
      v = "Fast DDS";
      break;
    case 0x0110:
      v = "Cyclone DDS";
      break;
    default:
      // Cyclone DDS does not put its vendor id in the GUID; it is the one that announces these.
      v = !process.empty() || !hostname.empty()
              ? "Cyclone DDS"
              : "vendor " + hex_bytes(guid.data(), 1) + "." + hex_bytes(guid.data() + 1, 1);
  }
  if (ptgraph) return "ptgraph (" + v + ")";
  return v;
}

void RigView::participant_seen(ParticipantInfo info, std::int64_t now_ns) {
  auto it = participants_.find(info.guid);
  if (it == participants_.end()) {
    info.first_seen_ns = now_ns;
    info.last_seen_ns = now_ns;
    info.alive = true;
    participants_.emplace(info.guid, std::move(info));
    return;
  }
  auto& p = it->second;
  const auto first = p.first_seen_ns;
  const auto returns = p.returns + (p.alive ? 0U : 1U);
  const bool is_self = p.is_self;
  p = std::move(info);
  p.first_seen_ns = first;
  p.last_seen_ns = now_ns;
  p.returns = returns;
  p.alive = true;
  p.is_self = p.is_self || is_self;
}

void RigView::participant_gone(const Guid& guid, std::int64_t now_ns) {
  const auto it = participants_.find(guid);
  if (it == participants_.end() || !it->second.alive) return;
  it->second.alive = false;
  it->second.lost_since_ns = now_ns;
  // Its endpoints went with it.
  for (auto e = endpoints_.begin(); e != endpoints_.end();) {
    e = e->second.participant == guid ? endpoints_.erase(e) : std::next(e);
  }
}

void RigView::endpoint_seen(EndpointInfo info) {
  endpoints_[info.guid] = std::move(info);
}

void RigView::endpoint_gone(const Guid& guid) {
  endpoints_.erase(guid);
}

void RigView::heartbeat_received(const std::string& graph, const msg::Heartbeat& h,
                                 std::int64_t now_ns) {
  auto& r = hosts_[{graph, h.host().to_string()}];
  r.graph = graph;
  r.host = h.host().to_string();
  if (r.lost) {
    r.lost = false;
    r.returned_at_ns = now_ns;
    ++r.returns;
  }
  r.heartbeat_received_ns = now_ns;
  r.heartbeat_pid = h.pid();
  r.heartbeat_machine = h.machine().to_string();
  r.heartbeat_started_ns = h.started_ns();
  r.joining = h.joining();
  r.heartbeat_bytes = msgs::serialized_size(h);
}

void RigView::status_received(const msg::HostStatus& s, std::int64_t now_ns) {
  auto& r = hosts_[{s.graph().to_string(), s.host().to_string()}];
  r.graph = s.graph().to_string();
  r.host = s.host().to_string();
  r.status = s;
  r.status_received_ns = now_ns;
  r.status_bytes = msgs::serialized_size(s);
}

void RigView::advance(std::int64_t now_ns) {
  for (auto& [key, r] : hosts_) {
    const std::int64_t heard = std::max(r.heartbeat_received_ns, r.status_received_ns);
    if (!r.lost && heard != 0 && now_ns - heard > lost_after_ns_) {
      r.lost = true;
      r.lost_since_ns = heard;
    }
  }
}

const HostRecord* RigView::host_of(const ParticipantInfo& p) const {
  if (p.ptgraph && !p.ptgraph->host.empty()) {
    const auto it = hosts_.find({p.ptgraph->graph, p.ptgraph->host});
    if (it != hosts_.end()) return &it->second;
  }
  const std::string prefix = guid_prefix_hex(p.guid);
  for (const auto& [key, r] : hosts_) {
    if (r.status && r.status->participant().to_string() == prefix) return &r;
  }
  return nullptr;
}

const ParticipantInfo* RigView::participant(const Guid& guid) const {
  Guid key{};
  std::copy_n(guid.begin(), 12, key.begin());
  // Endpoint GUIDs share their participant's prefix; the participant's entity id is 0x000001c1.
  key[12] = 0;
  key[13] = 0;
  key[14] = 1;
  key[15] = 0xc1;
  const auto it = participants_.find(key);
  if (it != participants_.end()) return &it->second;
  const auto exact = participants_.find(guid);
  return exact == participants_.end() ? nullptr : &exact->second;
}

std::vector<std::string> RigView::graphs() const {
  std::set<std::string> names;
  for (const auto& [guid, p] : participants_) {
    if (p.ptgraph) names.insert(p.ptgraph->graph);
  }
  for (const auto& [key, r] : hosts_) names.insert(key.first);
  return {names.begin(), names.end()};
}

}  // namespace ptg::spy
