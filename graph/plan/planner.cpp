#include "graph/plan/planner.hpp"

#include "graph/model/json.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

namespace ptg::graph {

const char* transport_name(Transport t) {
  return t == Transport::kLan ? "LAN" : "in-process";
}

namespace {

std::string mbps_text(double v) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), v >= 10 ? "%.0f" : v >= 0.1 ? "%.2f" : "%.4f", v);
  return buf.data();
}

// Traffic of every output of every component, writers before their readers (Kahn order), so
// that a component passing its input on (traffic::forwarded) carries the input's size and rate.
// An input closing a declared feedback loop counts, in a second pass, what its writers send
// with every feedback input still empty: the loop's bound as the contracts declare it. What is
// left in a reported cycle is computed with the traffic known so far.
std::map<std::pair<std::size_t, std::string>, component::Traffic> output_traffic(
    const ResolvedGraph& g) {
  const std::size_t n = g.components.size();
  std::vector<std::size_t> pending(n, 0);
  std::vector<std::vector<std::size_t>> next(n);
  // Each component's bindings, found once: (topic, port, feedback).
  struct Read {
    std::string topic;
    std::string port;
    bool feedback = false;
  };
  std::vector<std::vector<Read>> reads(n);
  std::vector<std::vector<std::pair<std::string, std::string>>> writes(n);
  bool has_feedback = false;
  for (const auto& [name, topic] : g.topics) {
    for (const auto& r : topic.readers) reads[r.component].push_back({name, r.port, r.feedback});
    for (const auto& w : topic.writers) writes[w.component].emplace_back(name, w.port);
    for (const auto& r : topic.readers) {
      has_feedback = has_feedback || r.feedback;
      if (r.feedback) continue;
      for (const auto& w : topic.writers) {
        ++pending[r.component];
        next[w.component].push_back(r.component);
      }
    }
  }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    if (pending[i] == 0) order.push_back(i);
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    for (const auto r : next[order[k]]) {
      if (--pending[r] == 0) order.push_back(r);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (pending[i] != 0) order.push_back(i);
  }

  // Bytes per second and messages per second written to each topic.
  struct Flow {
    double bytes_per_second = 0;
    double messages_per_second = 0;
  };
  std::map<std::pair<std::size_t, std::string>, component::Traffic> traffic;
  const auto pass = [&](const std::map<std::string, Flow>& feedback_flow) {
    std::map<std::string, Flow> flow;
    for (const auto i : order) {
      const auto& c = g.components[i];
      if (c.contract == nullptr) continue;
      std::map<std::string, Flow> arriving;
      for (const auto& r : reads[i]) {
        const auto& source = r.feedback ? feedback_flow : flow;
        const auto it = source.find(r.topic);
        if (it == source.end()) continue;
        arriving[r.port].bytes_per_second += it->second.bytes_per_second;
        arriving[r.port].messages_per_second += it->second.messages_per_second;
      }
      component::InputTraffic inputs;
      for (const auto& [port, f] : arriving) {
        inputs[port] = {f.messages_per_second > 0 ? f.bytes_per_second / f.messages_per_second : 0,
                        f.messages_per_second};
      }
      for (const auto& port : c.contract->outputs()) {
        component::Traffic t;
        try {
          if (port.traffic) t = port.traffic(c.params, inputs);
        } catch (const std::exception&) {
          // A model reading a param that failed validation: already reported, count nothing.
        }
        traffic[{i, port.name}] = t;
        for (const auto& [topic, written_port] : writes[i]) {
          if (written_port != port.name) continue;
          flow[topic].bytes_per_second += t.bytes_per_message * t.messages_per_second;
          flow[topic].messages_per_second += t.messages_per_second;
        }
      }
    }
    return flow;
  };
  const auto open_loop = pass({});
  if (has_feedback) pass(open_loop);
  return traffic;
}

// The budget error stands at the reader of the heaviest stream crossing the LAN, the edge to
// move, and names where the budget comes from.
void report_over_budget(
    const ResolvedGraph& g, const Plan& plan,
    const std::map<std::pair<std::size_t, std::string>, component::Traffic>& traffic,
    const LanBudgetSource& budget, Diagnostics& diags) {
  std::string table;
  constexpr std::size_t kShown = 8;  // the heaviest links; the plan has them all
  for (std::size_t i = 0; i < plan.links.size() && i < kShown; ++i) {
    const auto& l = plan.links[i];
    table += "\n    " + l.from + " -> " + l.to + ": " + mbps_text(l.mbit_per_second) + " Mbit/s (";
    for (std::size_t k = 0; k < l.topics.size(); ++k) table += (k ? ", " : "") + l.topics[k];
    table += ")";
  }
  if (plan.links.size() > kShown) {
    table += "\n    ... " + std::to_string(plan.links.size() - kShown) +
             " more host pairs (ptgraph plan lists them all)";
  }
  // The heaviest (writer, reader) pair on different hosts.
  const Endpoint* heaviest = nullptr;
  std::string heaviest_topic;
  std::string heaviest_writer;
  double heaviest_mbps = -1;
  for (const auto& [name, topic] : g.topics) {
    for (const auto& w : topic.writers) {
      const auto it = traffic.find({w.component, w.port});
      const double mbps = it == traffic.end() ? 0 : it->second.mbit_per_second();
      for (const auto& r : topic.readers) {
        const auto& writer = g.components[w.component];
        const auto& reader = g.components[r.component];
        if (writer.host.empty() || reader.host.empty() || writer.host == reader.host) continue;
        if (mbps > heaviest_mbps) {
          heaviest_mbps = mbps;
          heaviest = &r;
          heaviest_topic = name;
          heaviest_writer = writer.name + " on " + writer.host;
        }
      }
    }
  }
  const std::string source =
      budget.given
          ? "lan.budget_mbps at " + budget.where.file + ":" + std::to_string(budget.where.line) +
                ":" + std::to_string(budget.where.column)
          : "the default; set lan.budget_mbps in " + budget.where.file +
                (budget.where.line > 0 ? ":" + std::to_string(budget.where.line) : "");
  const std::string message = "the LAN carries an estimated " +
                              mbps_text(plan.lan_mbit_per_second) + " Mbit/s, over the budget of " +
                              mbps_text(plan.budget_mbit_per_second) + " Mbit/s (" + source +
                              "):" + table;
  if (heaviest == nullptr) {
    diags.error(budget.where, "lan.budget_mbps", message,
                "move the heaviest readers next to their writers, or raise lan.budget_mbps");
    return;
  }
  const auto& reader = g.components[heaviest->component];
  diags.error(heaviest->where, "components." + reader.name + ".inputs." + heaviest->port, message,
              "the heaviest crossing is this input: topic '" + heaviest_topic + "' (" +
                  mbps_text(heaviest_mbps) + " Mbit/s) from " + heaviest_writer + " to " +
                  reader.name + " on " + reader.host +
                  "; run the reader next to its writer, or raise lan.budget_mbps");
}

}  // namespace

Plan make_plan(const ResolvedGraph& g, Diagnostics& diags, const LanBudgetSource& budget) {
  Plan plan;
  plan.budget_mbit_per_second = g.lan_budget_mbps;
  for (const auto& h : g.hosts) {
    HostPlan hp{h, {}};
    for (const auto& c : g.components) {
      if (c.host == h) hp.components.push_back(c.name);
    }
    plan.hosts.push_back(std::move(hp));
  }

  const auto traffic = output_traffic(g);
  std::map<std::pair<std::string, std::string>, LinkPlan> links;
  for (const auto& [name, topic] : g.topics) {
    TopicPlan tp;
    tp.topic = name;
    tp.type = topic.type;
    tp.external = topic.external;
    std::set<std::string> reader_hosts;
    for (const auto& r : topic.readers) {
      if (!g.components[r.component].host.empty())
        reader_hosts.insert(g.components[r.component].host);
    }
    // frames.topics feed the transform buffer of every host that runs components.
    if (std::find(g.transform_topics.begin(), g.transform_topics.end(), name) !=
        g.transform_topics.end()) {
      for (const auto& c : g.components) {
        if (!c.host.empty()) reader_hosts.insert(c.host);
      }
    }
    tp.reader_hosts.assign(reader_hosts.begin(), reader_hosts.end());
    const bool forbidden = g.forbidden_types.contains(topic.type);
    for (const auto& w : topic.writers) {
      const auto& writer = g.components[w.component];
      if (writer.host.empty()) continue;
      if (std::find(tp.writer_hosts.begin(), tp.writer_hosts.end(), writer.host) ==
          tp.writer_hosts.end()) {
        tp.writer_hosts.push_back(writer.host);
      }
      const auto it = traffic.find({w.component, w.port});
      const component::Traffic t = it == traffic.end() ? component::Traffic{} : it->second;
      tp.bytes_per_message = std::max(tp.bytes_per_message, t.bytes_per_message);
      tp.messages_per_second += t.messages_per_second;
      tp.mbit_per_second += t.mbit_per_second();
      tp.mbit_per_second_by_writer[writer.name] += t.mbit_per_second();
      for (const auto& rh : reader_hosts) {
        if (rh == writer.host) continue;
        tp.transport = Transport::kLan;
        tp.lan_mbit_per_second += t.mbit_per_second();
        auto& link = links[{writer.host, rh}];
        link.from = writer.host;
        link.to = rh;
        link.mbit_per_second += t.mbit_per_second();
        if (std::find(link.topics.begin(), link.topics.end(), name) == link.topics.end()) {
          link.topics.push_back(name);
        }
        if (!forbidden) continue;
        tp.forbidden_crossing = true;
        for (const auto& r : topic.readers) {
          const auto& reader = g.components[r.component];
          if (reader.host != rh) continue;
          diags.error(r.where, "components." + reader.name + ".inputs." + r.port,
                      "topic '" + name + "' (" + topic.type + ", " +
                          mbps_text(t.mbit_per_second()) + " Mbit/s) would cross the LAN from " +
                          writer.host + " to " + rh + ": " + topic.type +
                          " may not leave its host (lan.forbid)",
                      "run " + reader.name + " on " + writer.host + ", next to its writer " +
                          writer.name + ", and send its results instead");
        }
      }
    }
    plan.topics.push_back(std::move(tp));
  }
  for (auto& [pair, link] : links) {
    plan.lan_mbit_per_second += link.mbit_per_second;
    plan.links.push_back(std::move(link));
  }
  std::sort(plan.links.begin(), plan.links.end(), [](const LinkPlan& a, const LinkPlan& b) {
    return a.mbit_per_second > b.mbit_per_second;
  });
  if (plan.lan_mbit_per_second > plan.budget_mbit_per_second) {
    report_over_budget(g, plan, traffic, budget, diags);
  }
  return plan;
}

std::vector<TopicBinding> host_bindings(const ResolvedGraph& g, const Plan& plan,
                                        const std::string& host) {
  std::vector<TopicBinding> bindings;
  for (const auto& tp : plan.topics) {
    const auto it = g.topics.find(tp.topic);
    if (it == g.topics.end()) continue;
    const Topic& topic = it->second;
    TopicBinding b;
    b.topic = tp.topic;
    b.type = tp.type;
    for (const auto& w : topic.writers) {
      if (g.components[w.component].host == host) b.writers.push_back(w);
    }
    for (const auto& r : topic.readers) {
      if (g.components[r.component].host == host) b.readers.push_back(r);
    }
    b.feeds_transforms = std::find(g.transform_topics.begin(), g.transform_topics.end(),
                                   tp.topic) != g.transform_topics.end();
    if (b.writers.empty() && b.readers.empty() && !b.feeds_transforms) continue;
    for (const auto& h : tp.writer_hosts) {
      if (h != host) b.other_writer_hosts.push_back(h);
    }
    for (const auto& h : tp.reader_hosts) {
      if (h != host) b.other_reader_hosts.push_back(h);
    }
    const bool forbidden = g.forbidden_types.contains(tp.type);
    if (!b.readers.empty() && (!b.other_writer_hosts.empty() || tp.external)) {
      b.dds_reader =
          forbidden && b.other_writer_hosts.empty() ? DdsReach::kThisHost : DdsReach::kLan;
    } else if (b.feeds_transforms && !b.other_writer_hosts.empty()) {
      b.dds_reader = DdsReach::kLan;
    }
    if (!b.writers.empty() &&
        (!b.other_reader_hosts.empty() || tp.external || !b.other_writer_hosts.empty())) {
      b.dds_writer =
          forbidden && b.other_reader_hosts.empty() ? DdsReach::kThisHost : DdsReach::kLan;
    } else if (!b.writers.empty()) {
      // Observers: a spy on the LAN for a small type; `spy snapshot` on this host for a heavy
      // one, whose writer never reaches the LAN.
      b.dds_writer = forbidden ? DdsReach::kThisHost : DdsReach::kLan;
      b.observable = true;
    }
    bindings.push_back(std::move(b));
  }
  return bindings;
}

std::string plan_table(const Plan& plan) {
  std::string out;
  out += "hosts\n";
  for (const auto& h : plan.hosts) {
    out += "  " + h.host + ":";
    for (const auto& c : h.components) out += " " + c;
    out += h.components.empty() ? " (none)\n" : "\n";
  }
  std::size_t width = 5;
  for (const auto& t : plan.topics) width = std::max(width, t.topic.size());
  std::array<char, 512> line{};
  std::snprintf(line.data(), line.size(), "\ntopics\n  %-*s  %-16s %-10s %10s  %s\n",
                static_cast<int>(width), "topic", "type", "transport", "Mbit/s",
                "writer -> readers");
  out += line.data();
  for (const auto& t : plan.topics) {
    std::string route;
    for (std::size_t i = 0; i < t.writer_hosts.size(); ++i)
      route += (i ? "," : "") + t.writer_hosts[i];
    route += " ->";
    for (const auto& r : t.reader_hosts) route += " " + r;
    if (t.reader_hosts.empty()) route += t.external ? " (outside the graph)" : " (no reader)";
    if (t.forbidden_crossing) route += "  FORBIDDEN";
    std::snprintf(line.data(), line.size(), "  %-*s  %-16s %-10s %10s  %s\n",
                  static_cast<int>(width), t.topic.c_str(), t.type.c_str(),
                  transport_name(t.transport), mbps_text(t.mbit_per_second).c_str(), route.c_str());
    out += line.data();
  }
  out += "\nLAN\n";
  for (const auto& l : plan.links) {
    out += "  " + l.from + " -> " + l.to + ": " + mbps_text(l.mbit_per_second) + " Mbit/s\n";
  }
  out += "  total " + mbps_text(plan.lan_mbit_per_second) + " of " +
         mbps_text(plan.budget_mbit_per_second) + " Mbit/s budget\n";
  return out;
}

std::string plan_json(const Plan& plan) {
  std::string out = "{\n  \"hosts\": [";
  for (std::size_t i = 0; i < plan.hosts.size(); ++i) {
    out += std::string(i ? "," : "") + "\n    {\"host\": " + json::quote(plan.hosts[i].host) +
           ", \"components\": " + json::list(plan.hosts[i].components) + "}";
  }
  out += "\n  ],\n  \"topics\": [";
  for (std::size_t i = 0; i < plan.topics.size(); ++i) {
    const auto& t = plan.topics[i];
    out += std::string(i ? "," : "") + "\n    {\"topic\": " + json::quote(t.topic) +
           ", \"type\": " + json::quote(t.type) +
           ", \"transport\": " + json::quote(transport_name(t.transport)) +
           ", \"writer_hosts\": " + json::list(t.writer_hosts) +
           ", \"reader_hosts\": " + json::list(t.reader_hosts) +
           ", \"bytes_per_message\": " + json::number(t.bytes_per_message) +
           ", \"messages_per_second\": " + json::number(t.messages_per_second) +
           ", \"mbit_per_second\": " + json::number(t.mbit_per_second) +
           ", \"lan_mbit_per_second\": " + json::number(t.lan_mbit_per_second) +
           ", \"forbidden_crossing\": " + (t.forbidden_crossing ? "true" : "false") +
           ", \"external\": " + (t.external ? "true" : "false") + "}";
  }
  out += "\n  ],\n  \"links\": [";
  for (std::size_t i = 0; i < plan.links.size(); ++i) {
    const auto& l = plan.links[i];
    out += std::string(i ? "," : "") + "\n    {\"from\": " + json::quote(l.from) +
           ", \"to\": " + json::quote(l.to) +
           ", \"mbit_per_second\": " + json::number(l.mbit_per_second) +
           ", \"topics\": " + json::list(l.topics) + "}";
  }
  out += "\n  ],\n  \"lan_mbit_per_second\": " + json::number(plan.lan_mbit_per_second) +
         ",\n  \"budget_mbit_per_second\": " + json::number(plan.budget_mbit_per_second) + "\n}\n";
  return out;
}

}  // namespace ptg::graph
