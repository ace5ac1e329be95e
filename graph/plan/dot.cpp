#include "graph/plan/dot.hpp"

#include <cstdio>
#include <map>

namespace ptg::graph {

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '\\';  // backslashes stay: labels use \n line breaks
    out += c;
  }
  return out + "\"";
}

std::string rate(double mbps) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), mbps >= 10 ? "%.0f Mbit/s" : "%.2f Mbit/s", mbps);
  return buf.data();
}

}  // namespace

std::string to_dot(const ResolvedGraph& g, const Plan& plan) {
  std::map<std::string, const TopicPlan*> topic_plans;
  for (const auto& t : plan.topics) topic_plans[t.topic] = &t;

  std::string out = "digraph " + quoted(g.name.empty() ? "graph" : g.name) + " {\n";
  out += "  rankdir=LR;\n  compound=true;\n  fontname=\"Helvetica\";\n";
  out +=
      "  node [shape=box, style=\"rounded,filled\", fillcolor=\"#f5f5f5\", "
      "fontname=\"Helvetica\"];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  out += "  label=" +
         quoted(g.name + ": LAN " + rate(plan.lan_mbit_per_second) + " of " +
                rate(plan.budget_mbit_per_second)) +
         ";\n  labelloc=t;\n";
  for (const auto& h : plan.hosts) {
    out += "  subgraph " + quoted("cluster_" + h.host) + " {\n";
    out += "    label=" + quoted("host " + h.host) +
           ";\n    style=\"rounded\";\n    color=\"#888888\";\n";
    for (const auto& name : h.components) {
      for (const auto& c : g.components) {
        if (c.name != name) continue;
        const bool runnable = c.contract == nullptr || c.contract->runnable();
        out += "    " + quoted(c.name) + " [label=" + quoted(c.name + "\\n" + c.type) +
               (runnable ? "" : ", fillcolor=\"#fff6d5\"") + "];\n";
      }
    }
    out += "  }\n";
  }
  for (const auto& [name, topic] : g.topics) {
    const auto* tp = topic_plans.count(name) != 0 ? topic_plans[name] : nullptr;
    if (topic.readers.empty()) {
      // A sink-less topic: drawn as a plain label so that it still shows.
      out += "  " + quoted("topic:" + name) +
             " [shape=plaintext, style=\"\", label=" + quoted(name + "\\n" + topic.type) + "];\n";
    }
    for (const auto& w : topic.writers) {
      const auto& writer = g.components[w.component];
      if (topic.readers.empty()) {
        out += "  " + quoted(writer.name) + " -> " + quoted("topic:" + name) + " [style=dashed];\n";
        continue;
      }
      double writer_mbps = 0;
      if (tp != nullptr) {
        const auto it = tp->mbit_per_second_by_writer.find(writer.name);
        writer_mbps = it == tp->mbit_per_second_by_writer.end() ? 0.0 : it->second;
      }
      const std::string label = name + "\\n" + topic.type + ", " + rate(writer_mbps);
      for (const auto& r : topic.readers) {
        const auto& reader = g.components[r.component];
        const bool lan = !writer.host.empty() && !reader.host.empty() && writer.host != reader.host;
        const bool forbidden = lan && g.forbidden_types.contains(topic.type);
        std::string attrs = "label=" + quoted(label);
        if (forbidden) {
          attrs += ", color=red, fontcolor=red, penwidth=3";
        } else if (lan) {
          attrs += ", color=\"#1f5fbf\", fontcolor=\"#1f5fbf\", penwidth=2";
        }
        if (r.feedback) attrs += ", style=dotted, constraint=false";
        out += "  " + quoted(writer.name) + " -> " + quoted(reader.name) + " [" + attrs + "];\n";
      }
    }
  }
  out += "}\n";
  return out;
}

}  // namespace ptg::graph
