#include "graph/spy/reports.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "graph/model/wire_names.hpp"
#include "graph/spy/report_text.hpp"

namespace ptg::spy {

using namespace detail;  // NOLINT(google-build-using-namespace): this library's own helpers

namespace {

// One sample on the wire: RTPS header 20 + INFO_TS 12 + DATA header 24 + UDP 8 around the
// payload, in IP fragments of 1480 bytes, each with IPv4 20 + Ethernet 14 (the veth counts
// frames without preamble and CRC).
double wire_bytes(double payload) {
  const double datagram = payload + 20 + 12 + 24 + 8;
  return datagram + std::ceil(datagram / 1480) * (20 + 14);
}
// Metatraffic, measured on one veth of the three-host mesh of tests/tools/spy_test.sh (a raw
// capture while the demo ran; every figure on the wire, Ethernet header included):
// - a ptgraph host's participant announces itself (SPDP, 566 bytes) every 3 s to each of the
//   32 participant ports it probes on every peer (dds::ParticipantConfig's
//   participants_per_peer), and once more to each participant it discovered there;
// - a reliable writer sends a HEARTBEAT (154 bytes) every 100 ms (graph/dds) while a reader
//   has not acknowledged its last sample, and the reader answers with an ACKNACK (166 bytes):
//   up to 10 a second each way per reader host, fewer for a writer that writes less often
//   (0 to 10 a second were seen for the 1 Hz status and 4 Hz heartbeats together);
// - the spy's own participant (Cyclone DDS: its announcements to 10 participant indices of
//   each peer every 4.4 s, its acknowledgements) sends about 1200 bytes a second to each host.
constexpr double kSpdpWireBytes = 566;
constexpr double kSpdpPeriodS = 3;
constexpr double kProbedPortsPerPeer = 32;
constexpr double kHeartbeatWireBytes = 154;
constexpr double kAcknackWireBytes = 166;
constexpr double kHeartbeatsPerSecond = 10;
constexpr double kSpyToHostWireBytesPerSecond = 1200;
// The runtime's own topics, at HostOptions' default periods.
constexpr double kStatusPerSecond = 1;
constexpr double kHeartbeatPerSecond = 4;

}  // namespace

// ---------------------------------------------------------------- bw

Bandwidth bandwidth(const SpyContext& c) {
  Bandwidth bw;
  bw.time_ns = c.now_ns;
  std::map<std::pair<std::string, std::string>, LinkRow> links;
  const auto hosts = hosts_known(c);
  // Which hosts read each DDS topic over the LAN (discovery: their DDS readers).
  std::map<std::string, std::set<std::string>> reader_hosts;
  std::map<std::string, std::set<std::string>> reliable_reader_hosts;
  for (const auto& [guid, e] : c.view->endpoints()) {
    if (e.writer) continue;
    const auto* p = c.view->participant(e.participant);
    if (p == nullptr || !p->ptgraph || p->ptgraph->host.empty()) continue;
    reader_hosts[e.topic].insert(p->ptgraph->host);
    if (e.qos.reliable) reliable_reader_hosts[e.topic].insert(p->ptgraph->host);
  }
  const auto link = [&](const std::string& from, const std::string& to) -> LinkRow& {
    auto& l = links[{from, to}];
    l.from = from;
    l.to = to;
    return l;
  };
  std::set<std::string> up_hosts;
  for (const auto& [key, rec] : c.view->hosts()) {
    if (rec.status && !rec.lost) up_hosts.insert(rec.host);
  }
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || rec.lost) continue;
    const std::string& graph_name = key.first;
    const std::string& from = rec.host;
    const auto send = [&](const std::string& dds, const std::string& label, double bytes_per_s,
                          double messages_per_s) {
      for (const auto& to : reader_hosts[dds]) {
        if (to == from) continue;
        auto& l = link(from, to);
        l.payload_mbps += mbps(bytes_per_s);
        const double each = messages_per_s > 0 ? bytes_per_s / messages_per_s : 0;
        l.wire_mbps += mbps(messages_per_s * wire_bytes(each));
        if (reliable_reader_hosts[dds].contains(to)) {
          const double heartbeats = std::min(kHeartbeatsPerSecond, messages_per_s);
          l.wire_mbps += mbps(heartbeats * kHeartbeatWireBytes);
          link(to, from).wire_mbps += mbps(heartbeats * kAcknackWireBytes);
        }
        if (!label.empty() &&
            std::find(l.topics.begin(), l.topics.end(), label) == l.topics.end()) {
          l.topics.push_back(label);
        }
      }
    };
    for (const auto& comp : rec.status->components()) {
      for (const auto& port : comp.ports()) {
        if (port.is_input()) continue;
        send(graph::dds_topic_name(graph_name, port.topic().to_string()), port.topic().to_string(),
             port.bytes_per_s(), port.messages_per_s());
      }
    }
    // The runtime's own topics: this host's status and heartbeats to every other host.
    const auto status_bytes = static_cast<double>(rec.status_bytes);
    const auto heartbeat_bytes = static_cast<double>(rec.heartbeat_bytes);
    send(graph::status_topic_name(graph_name), "", status_bytes * kStatusPerSecond,
         kStatusPerSecond);
    send(graph::heartbeat_topic_name(graph_name), "", heartbeat_bytes * kHeartbeatPerSecond,
         kHeartbeatPerSecond);
    // Discovery: this host's announcements to every other host up.
    for (const auto& to : up_hosts) {
      if (to == from) continue;
      const double discovered = to == c.spy_host ? 2 : 1;  // its participant, and the spy's
      link(from, to).wire_mbps +=
          mbps((kProbedPortsPerPeer + discovered) * kSpdpWireBytes / kSpdpPeriodS);
    }
    if (!c.spy_host.empty() && c.spy_host != from) {
      auto& l = link(from, c.spy_host);
      l.payload_mbps +=
          mbps(status_bytes * kStatusPerSecond + heartbeat_bytes * kHeartbeatPerSecond);
      l.wire_mbps += mbps(kStatusPerSecond * wire_bytes(status_bytes) +
                          kHeartbeatPerSecond * wire_bytes(heartbeat_bytes) +
                          (kStatusPerSecond + kHeartbeatPerSecond) * kHeartbeatWireBytes);
      if (std::find(l.topics.begin(), l.topics.end(), "(to the spy)") == l.topics.end()) {
        l.topics.push_back("(to the spy)");
      }
      link(c.spy_host, from).wire_mbps += mbps(kSpyToHostWireBytesPerSecond);
    }
  }
  // What the readers got: the inputs of the receiving host, one figure per topic.
  for (auto& [pair, l] : links) {
    for (const auto& [key, rec] : c.view->hosts()) {
      if (rec.host != l.to || !rec.status) continue;
      double bytes = 0;
      for (const auto& topic : l.topics) {
        double most = 0;
        for (const auto& comp : rec.status->components()) {
          for (const auto& port : comp.ports()) {
            if (port.is_input() && port.topic().to_string() == topic)
              most = std::max(most, port.bytes_per_s());
          }
        }
        bytes += most;
      }
      l.received_mbps = mbps(bytes);
    }
    if (c.plan != nullptr) {
      for (const auto& pl : c.plan->links) {
        if (pl.from == l.from && pl.to == l.to) l.plan_mbps = pl.mbit_per_second;
      }
      l.over_estimate = l.plan_mbps && l.payload_mbps > 1.5 * *l.plan_mbps;
    }
    bw.lan_wire_mbps += l.wire_mbps;
    bw.links.push_back(l);
  }
  for (const auto& [key, rec] : c.view->hosts()) {
    if (!rec.status || rec.lost) continue;
    HostTraffic h;
    h.host = rec.host;
    for (const auto& comp : rec.status->components()) {
      for (const auto& port : comp.ports()) {
        if (port.is_input()) continue;
        const double m = mbps(port.bytes_per_s());
        h.written_mbps += m;
        if (m > h.heaviest_mbps) {
          h.heaviest_mbps = m;
          h.heaviest_topic = port.topic().to_string();
        }
      }
    }
    for (const auto& l : bw.links) {
      if (l.from == h.host) h.lan_payload_mbps += l.payload_mbps;
    }
    bw.hosts.push_back(std::move(h));
  }
  if (c.plan != nullptr) {
    bw.budget_mbps = c.plan->budget_mbit_per_second;
    bw.over_budget = bw.lan_wire_mbps > *bw.budget_mbps;
  }
  std::sort(bw.links.begin(), bw.links.end(),
            [](const LinkRow& a, const LinkRow& b) { return a.wire_mbps > b.wire_mbps; });
  return bw;
}

std::string format_bandwidth(const Bandwidth& bw, bool as_json) {
  std::string out;
  if (as_json) {
    for (const auto& l : bw.links) {
      out += JsonLine()
                 .text("from", l.from)
                 .text("to", l.to)
                 .number("payload_mbps", l.payload_mbps)
                 .number("wire_mbps", l.wire_mbps)
                 .maybe("received_mbps", l.received_mbps)
                 .maybe("plan_mbps", l.plan_mbps)
                 .flag("over_estimate", l.over_estimate)
                 .raw("topics", json::list(l.topics))
                 .line();
    }
    for (const auto& h : bw.hosts) {
      out += JsonLine()
                 .text("host", h.host)
                 .number("written_mbps", h.written_mbps)
                 .number("lan_payload_mbps", h.lan_payload_mbps)
                 .text("heaviest_topic", h.heaviest_topic)
                 .number("heaviest_mbps", h.heaviest_mbps)
                 .line();
    }
    out += JsonLine()
               .text("total", "lan")
               .integer("time_ns", bw.time_ns)
               .number("wire_mbps", bw.lan_wire_mbps)
               .maybe("budget_mbps", bw.budget_mbps)
               .flag("over_budget", bw.over_budget)
               .line();
    return out;
  }
  Table t({"FROM", "TO", "PAYLOAD", "ON THE WIRE", "RECEIVED", "PLAN", "TOPICS"});
  for (const auto& l : bw.links) {
    std::string topics;
    for (const auto& x : l.topics) topics += (topics.empty() ? "" : " ") + x;
    t.add({l.from, l.to, fixed(l.payload_mbps, 3) + " Mbit/s", fixed(l.wire_mbps, 3) + " Mbit/s",
           l.received_mbps ? fixed(*l.received_mbps, 3) + " Mbit/s" : "",
           l.plan_mbps ? fixed(*l.plan_mbps, 3) + " Mbit/s" + (l.over_estimate ? " !" : "") : "",
           topics});
  }
  out = t.format();
  Table in_host({"HOST", "WRITTEN", "OF IT TO THE LAN", "HEAVIEST TOPIC"});
  for (const auto& h : bw.hosts) {
    in_host.add({h.host, fixed(h.written_mbps, 3) + " Mbit/s",
                 fixed(h.lan_payload_mbps, 3) + " Mbit/s",
                 h.heaviest_topic + " " + fixed(h.heaviest_mbps, 3) + " Mbit/s"});
  }
  if (!bw.hosts.empty()) out += "\n" + in_host.format() + "\n";
  out += "LAN " + fixed(bw.lan_wire_mbps, 3) + " Mbit/s on the wire" +
         (bw.budget_mbps ? " of a " + fixed(*bw.budget_mbps, 0) + " Mbit/s budget" : "") +
         (bw.over_budget ? ": OVER BUDGET" : "") + "\n";
  if (std::any_of(bw.links.begin(), bw.links.end(),
                  [](const LinkRow& l) { return l.over_estimate; })) {
    out += "! more than 50% above the plan's estimate\n";
  }
  return out;
}

}  // namespace ptg::spy
