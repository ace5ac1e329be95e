#include "graph/deploy/preflight.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "graph/model/json.hpp"

namespace ptg::deploy {
namespace fs = std::filesystem;

namespace {

graph::EdgeQos writer_qos(const graph::Topic& topic) {
  auto qos = graph::default_qos(topic.type);
  if (topic.writers.empty()) return qos;
  const auto& w = topic.writers.front();
  if (w.reliable) qos.reliable = *w.reliable;
  if (w.depth) qos.depth = *w.depth;
  if (w.transient_local) qos.transient_local = *w.transient_local;
  return qos;
}

// A component name from a topic name: letters, digits and underscores.
std::string name_part(const std::string& text) {
  std::string out;
  for (const char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// "68.1 GiB", "512.0 MiB": a disk's free space, rounded.
std::string free_text(std::uintmax_t kib) {
  const double gib = static_cast<double>(kib) / (1024.0 * 1024.0);
  return gib >= 1 ? fixed(gib, 1) + " GiB" : fixed(static_cast<double>(kib) / 1024.0, 1) + " MiB";
}

std::string signed_ms(double ms) {
  return (ms >= 0 ? "+" : "") + fixed(ms, 1) + " ms";
}

// A chrony tracking line's value: "Leap status     : Normal" -> "Normal".
std::string tracking_value(const std::vector<std::string>& lines, const std::string& key) {
  for (const auto& line : lines) {
    if (!line.starts_with(key)) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    auto value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    return value;
  }
  return {};
}

std::vector<std::string> strings(const YAML::Node& node) {
  std::vector<std::string> out;
  if (!node || !node.IsSequence()) return out;
  for (const auto& item : node) out.push_back(item.IsScalar() ? item.Scalar() : "");
  return out;
}

std::string text_of(const YAML::Node& node) {
  return node && node.IsScalar() ? node.Scalar() : std::string();
}

}  // namespace

std::vector<ProbeEdge> lan_edges(const graph::ResolvedGraph& graph, const graph::Plan& plan) {
  std::vector<ProbeEdge> edges;
  for (const auto& t : plan.topics) {
    if (t.transport != graph::Transport::kLan || t.forbidden_crossing) continue;
    const auto topic = graph.topics.find(t.topic);
    if (topic == graph.topics.end()) continue;
    for (const auto& from : t.writer_hosts) {
      // The writers on `from`: their share of the topic's traffic, in messages.
      double share = 0;
      for (const auto& [component, mbit] : t.mbit_per_second_by_writer) {
        const std::string& writer = component;  // a lambda may not capture a binding (C++17)
        const auto c = std::find_if(graph.components.begin(), graph.components.end(),
                                    [&](const auto& rc) { return rc.name == writer; });
        if (c != graph.components.end() && c->host == from) share += mbit;
      }
      const double fraction = t.mbit_per_second > 0
                                  ? share / t.mbit_per_second
                                  : 1.0 / static_cast<double>(t.writer_hosts.size());
      for (const auto& to : t.reader_hosts) {
        if (to == from) continue;
        ProbeEdge e;
        e.topic = t.topic;
        e.type = t.type;
        e.from = from;
        e.to = to;
        e.bytes_per_message = t.bytes_per_message;
        e.messages_per_second = t.messages_per_second * fraction;
        e.qos = writer_qos(topic->second);
        const std::string base = name_part(t.topic) + "_" + name_part(from);
        e.source = "probe_" + base;
        e.sink = "check_" + base + "_at_" + name_part(to);
        edges.push_back(std::move(e));
      }
    }
  }
  return edges;
}

std::string probe_graph_yaml(const graph::ResolvedGraph& graph, const std::vector<ProbeEdge>& edges,
                             const ProbeSettings& settings) {
  namespace json = graph::json;
  std::ostringstream out;
  out << "# The link probes of graph " << graph.name << ", written by ptgraph preflight.\n";
  out << "graph: " << graph.name << "-preflight\n";
  out << "dds: { domain: " << graph.domain << " }\n";
  out << "hosts: " << json::list(graph.hosts) << "\n";
  out << "lan: { budget_mbps: 100000, max_clock_offset_ms: "
      << json::number(graph.max_clock_offset_ms) << " }\n";
  out << "components:\n";
  std::set<std::string> sources;
  for (const auto& e : edges) {
    const std::string qos = std::string("reliable: ") + (e.qos.reliable ? "true" : "false") +
                            ", depth: " + std::to_string(e.qos.depth);
    const std::string topic = "preflight/" + e.source;
    if (sources.insert(e.source).second) {
      const double rate = std::max(0.01, e.messages_per_second * settings.rate_factor);
      const auto payload = settings.payload_bytes.find(e.source);
      out << "  " << e.source << ":\n    type: util.probe_source\n    host: " << e.from
          << "\n    params: { rate_hz: " << json::number(rate)
          << ", count: " << std::llround(rate * settings.seconds)
          << ", payload_bytes: " << (payload == settings.payload_bytes.end() ? 0 : payload->second)
          << ", start_after_s: " << json::number(settings.start_after_s) << " }\n"
          << "    outputs: { probes: { topic: " << topic << ", " << qos << " } }\n";
    }
    out << "  " << e.sink << ":\n    type: util.probe_sink\n    host: " << e.to
        << "\n    params: { report: " << json::quote(settings.report_dir + "/" + e.sink + ".yaml")
        << " }\n    inputs: { probes: { topic: " << topic << ", " << qos << " } }\n";
  }
  return out.str();
}

std::optional<HostFacts> read_host_facts(const fs::path& file, std::string& error) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  HostFacts f;
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    f.machine = text_of(root["machine"]);
    f.addresses = strings(root["addresses"]);
    f.version = text_of(root["version"]);
    f.current = text_of(root["current"]);
    if (root["chrony_rc"]) f.chrony_rc = root["chrony_rc"].as<int>();
    f.chrony = strings(root["chrony"]);
    if (root["disks"] && root["disks"].IsSequence()) {
      for (const auto& d : root["disks"]) {
        f.disks.push_back({text_of(d["dir"]), d["free_kb"].as<std::uintmax_t>(0)});
      }
    }
    fs::path probe = file;
    probe.replace_extension(".probe.json");
    if (fs::exists(probe, ec)) {
      const YAML::Node p = YAML::LoadFile(probe.string());
      if (p["rc"]) f.probe_rc = p["rc"].as<int>();
      f.probe_log = strings(p["log"]);
      if (p["reports"] && p["reports"].IsMap()) {
        for (const auto& kv : p["reports"]) f.reports[kv.first.Scalar()] = text_of(kv.second);
      }
    }
  } catch (const YAML::Exception& e) {
    error = file.string() + ": " + e.what();
    return std::nullopt;
  }
  return f;
}

std::vector<PreflightRow> evaluate_preflight(
    const DeployPlan& plan, const std::map<std::string, std::optional<HostFacts>>& facts,
    const std::map<std::string, double>& clock_offsets_ms, const std::vector<ProbeEdge>& edges,
    const ProbeSettings& settings, const PreflightLimits& limits) {
  std::vector<PreflightRow> rows;
  const auto answered = [&](const std::string& host) -> const HostFacts* {
    const auto it = facts.find(host);
    return it != facts.end() && it->second ? &*it->second : nullptr;
  };
  for (const auto& h : plan.hosts) {
    const auto* f = answered(h.name);
    rows.push_back({"ssh", h.name, f != nullptr,
                    f != nullptr ? "answers at " + h.inventory.ssh + " (machine " + f->machine + ")"
                                 : "no answer at " + h.inventory.ssh});
    if (f == nullptr) continue;
    const bool same_version = f->version == plan.version;
    const bool same_release = f->current == "releases/" + plan.release;
    rows.push_back(
        {"version", h.name, same_version && same_release,
         same_version && same_release
             ? "ptgraph " + f->version + ", release " + plan.release
             : (same_version ? ""
                             : "ptgraph " + (f->version.empty() ? "not installed" : f->version) +
                                   ", the plan's is " + plan.version + "; ") +
                   (same_release ? ""
                                 : "release " + (f->current.empty() ? "none" : f->current) +
                                       ", the plan's is releases/" + plan.release) +
                   " (ptgraph deploy ... push)"});
    const bool has_address = std::find(f->addresses.begin(), f->addresses.end(),
                                       h.inventory.address) != f->addresses.end();
    std::string addresses;
    for (const auto& a : f->addresses) addresses += (addresses.empty() ? "" : ", ") + a;
    rows.push_back(
        {"address", h.name, has_address,
         h.inventory.address + (has_address ? " is one of its addresses"
                                            : " is none of its addresses (" +
                                                  (addresses.empty() ? "none" : addresses) + ")")});
  }
  // No two hosts on one address or one machine.
  {
    std::map<std::string, std::vector<std::string>> by_address;
    std::map<std::string, std::vector<std::string>> by_machine;
    for (const auto& h : plan.hosts) {
      by_address[h.inventory.address].push_back(h.name);
      if (const auto* f = answered(h.name)) by_machine[f->machine].push_back(h.name);
    }
    std::string clash;
    const auto note = [&](const auto& groups, const std::string& what) {
      for (const auto& [key, hosts] : groups) {
        if (hosts.size() < 2) continue;
        std::string names;
        for (const auto& n : hosts) {
          if (!names.empty()) names += " and ";
          names += n;
        }
        if (!clash.empty()) clash += "; ";
        clash.append(names).append(" share ").append(what).append(" ").append(key);
      }
    };
    note(by_address, "the address");
    note(by_machine, "the machine");
    rows.push_back({"unique", "every host", clash.empty(),
                    clash.empty() ? std::to_string(plan.hosts.size()) +
                                        " hosts on as many addresses and machines"
                                  : clash});
  }
  const std::string limit = fixed(limits.max_clock_offset_ms, 0) + " ms";
  for (const auto& h : plan.hosts) {
    const auto* f = answered(h.name);
    if (f == nullptr) continue;
    std::string detail;
    bool ok = true;
    if (!h.master) {
      const auto offset = clock_offsets_ms.find(h.name);
      if (offset == clock_offsets_ms.end()) {
        ok = false;
        detail = "no offset measured (its probe run was not heard)";
      } else {
        ok = std::fabs(offset->second) <= limits.max_clock_offset_ms;
        detail = signed_ms(offset->second) + " to the master (limit " + limit + ")";
      }
      detail += "; ";
    }
    const std::string leap = tracking_value(f->chrony, "Leap status");
    const std::string reference = tracking_value(f->chrony, "Reference ID");
    if (f->chrony_rc != 0) {
      ok = false;
      detail += "chrony is not running (chronyc tracking failed)";
    } else if (leap != "Normal") {
      ok = false;
      detail += "chrony is not synchronised (leap status " + leap + ")";
    } else if (reference.starts_with("7F7F0101")) {
      detail += "chrony serves its local clock (local stratum)";
    } else {
      detail += "chrony synchronised to " + reference;
    }
    rows.push_back({"clock", h.name, ok, detail});
    for (const auto& d : f->disks) {
      const bool enough = d.free_kb >= limits.min_free_mb * 1024;
      rows.push_back({"disk", h.name, enough,
                      free_text(d.free_kb) + " free at " + d.dir + " (it writes there; " +
                          (enough ? "" : "needs ") + "at least " +
                          files::size_text(limits.min_free_mb << 20) + ")"});
    }
  }
  // Why a host's probe graph carried nothing, when it did not run to its end: its exit status
  // and the last line of its log.
  const auto probe_failure = [&](const HostFacts* f, const std::string& host) -> std::string {
    if (f == nullptr || f->probe_rc == 0) return "";
    std::string why = f->probe_rc < 0
                          ? "the probe graph did not run on " + host
                          : "the probe graph on " + host + " exited " + std::to_string(f->probe_rc);
    if (!f->probe_log.empty()) why += ": " + f->probe_log.back();
    return why;
  };
  const auto probe_failures = [&](const std::string& a, const std::string& b) {
    std::string why = probe_failure(answered(a), a);
    const std::string other = probe_failure(answered(b), b);
    if (!other.empty()) why += (why.empty() ? "" : "; ") + other;
    return why;
  };
  // Discovery per host pair, then each edge's probe.
  std::map<std::pair<std::string, std::string>, bool> pairs;
  std::vector<PreflightRow> links;
  for (const auto& e : edges) {
    const auto* reader = answered(e.to);
    const auto* writer = answered(e.from);
    const std::string subject = e.topic + " " + e.from + " -> " + e.to;
    const double rate = std::max(0.01, e.messages_per_second * settings.rate_factor);
    const auto expected = static_cast<std::uint64_t>(std::llround(rate * settings.seconds));
    std::string report;  // none when the writer's host did not answer: its probe never ran
    if (reader != nullptr && writer != nullptr) {
      const auto r = reader->reports.find(e.sink);
      if (r != reader->reports.end()) report = r->second;
    }
    std::uint64_t received = 0;
    std::uint64_t missing = 0;
    double p99 = 0;
    if (!report.empty()) {
      try {
        const YAML::Node streams = YAML::Load(report)["streams"];
        for (const auto& s : streams) {
          received += s["received"].as<std::uint64_t>(0);
          missing += s["missing"].as<std::uint64_t>(0);
          p99 = std::max(p99, s["latency_p99_ms"].as<double>(0));
        }
      } catch (const YAML::Exception&) {
        report.clear();
      }
    }
    auto& discovered = pairs[{e.from, e.to}];
    discovered = discovered || received > 0;
    const double delivered =
        expected > 0 ? static_cast<double>(received) / static_cast<double>(expected) : 0;
    const bool carried =
        e.qos.reliable ? received >= expected && missing == 0 : delivered >= limits.min_delivered;
    const bool ok = !report.empty() && carried && p99 <= limits.max_latency_ms;
    const double mbit = rate * e.bytes_per_message * 8 / 1e6;
    const std::string stopped = report.empty() ? probe_failures(e.from, e.to) : "";
    std::string detail =
        report.empty() ? std::string(reader == nullptr   ? "its reader's host did not answer"
                                     : writer == nullptr ? "its writer's host did not answer"
                                     : !stopped.empty()  ? stopped
                                                         : "no report from the probe's reader")
                       : std::to_string(received) + "/" + std::to_string(expected) + " at " +
                             fixed(rate, 1) + " msg/s x " + fixed(e.bytes_per_message, 0) + " B (" +
                             fixed(mbit, 2) + " Mbit/s, " + fixed(settings.rate_factor, 0) +
                             "x planned), " + (e.qos.reliable ? "reliable" : "best effort") + ", " +
                             std::to_string(expected > received ? expected - received : 0) +
                             " not delivered, p99 " + fixed(p99, 1) + " ms" +
                             (p99 > limits.max_latency_ms
                                  ? " (over " + fixed(limits.max_latency_ms, 0) + " ms)"
                                  : "");
    links.push_back({"link", subject, ok, detail});
  }
  for (const auto& [pair, discovered] : pairs) {
    const std::string why = probe_failures(pair.first, pair.second);
    rows.push_back({"discovery", pair.first + " -> " + pair.second, discovered,
                    discovered    ? "DDS endpoints matched"
                    : why.empty() ? "no probe message arrived: not discovered, or blocked"
                                  : "no probe message arrived: " + why});
  }
  rows.insert(rows.end(), links.begin(), links.end());
  return rows;
}

std::string format_preflight(const std::vector<PreflightRow>& rows, bool json) {
  std::ostringstream out;
  std::size_t failed = 0;
  for (const auto& r : rows) failed += r.ok ? 0 : 1;
  if (json) {
    for (const auto& r : rows) {
      out << "{\"check\": " << graph::json::quote(r.check)
          << ", \"subject\": " << graph::json::quote(r.subject)
          << ", \"ok\": " << (r.ok ? "true" : "false")
          << ", \"detail\": " << graph::json::quote(r.detail) << "}\n";
    }
    return out.str();
  }
  std::size_t check_w = 5;
  std::size_t subject_w = 7;
  for (const auto& r : rows) {
    check_w = std::max(check_w, r.check.size());
    subject_w = std::max(subject_w, r.subject.size());
  }
  const auto pad = [](const std::string& s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  out << pad("CHECK", check_w) << "  " << pad("SUBJECT", subject_w) << "  RESULT  DETAIL\n";
  for (const auto& r : rows) {
    out << pad(r.check, check_w) << "  " << pad(r.subject, subject_w) << "  "
        << (r.ok ? "pass  " : "FAIL  ") << "  " << r.detail << "\n";
  }
  out << (failed == 0 ? "preflight: passed, " + std::to_string(rows.size()) + " checks"
                      : "preflight: FAILED, " + std::to_string(failed) + " of " +
                            std::to_string(rows.size()) + " checks")
      << "\n";
  return out.str();
}

}  // namespace ptg::deploy
