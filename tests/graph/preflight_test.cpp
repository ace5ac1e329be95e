// `ptgraph preflight` without machines: the LAN edges of a plan, the probe graph made from them
// (checked by the real loader and planner), the host facts the playbook writes, and the verdict
// of each check on facts that pass and on each way they can fail.
#include "graph/deploy/preflight.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

// Client c sends a reliable stream p (20 Hz) and a best-effort stream q (50 Hz, 1000 B) to
// master m; c also reads its own p (not a LAN edge).
struct Probed {
  testing::TempDir dir{"ptg_preflight_"};
  graph::CheckedGraph checked;
  deploy::DeployPlan plan;
  std::vector<deploy::ProbeEdge> edges;

  Probed() {
    const auto file = dir.file("g.yaml");
    std::ofstream(file) << "graph: g\nhosts: [m, c]\ncomponents:\n"
                           "  p_src: { type: util.probe_source, host: c, params: { rate_hz: 20 },\n"
                           "           outputs: { probes: p } }\n"
                           "  q_src: { type: util.probe_source, host: c,\n"
                           "           params: { rate_hz: 50, payload_bytes: 1000 },\n"
                           "           outputs: { probes: { topic: q, reliable: false } } }\n"
                           "  p_sink: { type: util.probe_sink, host: m, inputs: { probes: p } }\n"
                           "  p_local: { type: util.probe_sink, host: c, inputs: { probes: p } }\n"
                           "  q_sink: { type: util.probe_sink, host: m,\n"
                           "            inputs: { probes: { topic: q, reliable: false } } }\n";
    checked = graph::check_graph_file(file, component::builtin_registry());
    EXPECT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
    const auto inventory = dir.file("inventory.yaml");
    std::ofstream(inventory) << "hosts:\n  m: { address: 10.0.0.1, ssh: root@m }\n"
                                "  c: { address: 10.0.0.2, ssh: root@c }\n";
    graph::Diagnostics d;
    plan = deploy::plan_deploy(checked.document, checked.graph,
                               graph::load_inventory_file(inventory, d), inventory, dir.file(""),
                               "1.0", d);
    EXPECT_FALSE(d.has_errors()) << d.format();
    edges = deploy::lan_edges(checked.graph, checked.plan);
  }

  // Facts of two healthy hosts, with each probe's report as a sink writes it.
  std::map<std::string, std::optional<deploy::HostFacts>> healthy(
      const deploy::ProbeSettings& settings) const {
    deploy::HostFacts m;
    m.machine = "box-m";
    m.addresses = {"127.0.0.1", "10.0.0.1"};
    m.version = "1.0";
    m.current = "releases/" + plan.release;
    m.chrony_rc = 0;
    m.chrony = {"Reference ID    : 7F7F0101 ()", "Leap status     : Normal"};
    m.probe_rc = 0;
    m.disks = {{"/var/lib/ptgraph/g", 50u << 20}};
    auto c = m;
    c.machine = "box-c";
    c.addresses = {"10.0.0.2"};
    c.chrony = {"Reference ID    : 0A000001 (10.0.0.1)", "Leap status     : Normal"};
    for (const auto& e : edges) {
      const auto n = std::llround(e.messages_per_second * settings.rate_factor * settings.seconds);
      m.reports[e.sink] = report(static_cast<std::uint64_t>(n), 0, 4.5);
    }
    return {{"m", m}, {"c", c}};
  }

  static std::string report(std::uint64_t received, std::uint64_t missing, double p99_ms) {
    return "streams:\n  - source: x\n    received: " + std::to_string(received) +
           "\n    missing: " + std::to_string(missing) +
           "\n    latency_p99_ms: " + std::to_string(p99_ms) + "\n";
  }
};

const deploy::PreflightRow* row(const std::vector<deploy::PreflightRow>& rows,
                                const std::string& check, const std::string& subject) {
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& r) {
    return r.check == check && r.subject.find(subject) != std::string::npos;
  });
  return it == rows.end() ? nullptr : &*it;
}

bool all_ok(const std::vector<deploy::PreflightRow>& rows) {
  return std::all_of(rows.begin(), rows.end(), [](const auto& r) { return r.ok; });
}

TEST(Preflight, EachLanEdgeIsProbedWithItsSizeRateAndQos) {
  Probed g;
  ASSERT_EQ(g.edges.size(), 2U) << "p and q from c to m; c's own reader of p is no LAN edge";
  const auto& p = g.edges[0].topic == "p" ? g.edges[0] : g.edges[1];
  const auto& q = g.edges[0].topic == "q" ? g.edges[0] : g.edges[1];
  EXPECT_EQ(p.from, "c");
  EXPECT_EQ(p.to, "m");
  EXPECT_DOUBLE_EQ(p.messages_per_second, 20);
  EXPECT_TRUE(p.qos.reliable);
  EXPECT_FALSE(q.qos.reliable);
  EXPECT_DOUBLE_EQ(q.messages_per_second, 50);
  EXPECT_GT(q.bytes_per_message, 1000);

  // The probe graph is a graph the loader accepts; its probes carry each edge at 2x its rate,
  // for `seconds`, after `start_after_s`, at the payload asked.
  deploy::ProbeSettings settings;
  settings.report_dir = "/tmp/r";
  settings.payload_bytes[q.source] = 777;
  const auto file = g.dir.file("probe.yaml");
  std::ofstream(file) << deploy::probe_graph_yaml(g.checked.graph, g.edges, settings);
  const auto probe = graph::check_graph_file(file, component::builtin_registry());
  ASSERT_FALSE(probe.diagnostics.has_errors()) << probe.diagnostics.format();
  EXPECT_EQ(probe.graph.name, "g-preflight");
  EXPECT_EQ(probe.graph.hosts, g.checked.graph.hosts);
  const auto topic = [&](const std::string& name) -> const graph::TopicPlan* {
    for (const auto& t : probe.plan.topics) {
      if (t.topic == name) return &t;
    }
    return nullptr;
  };
  const auto* probe_p = topic("preflight/" + p.source);
  const auto* probe_q = topic("preflight/" + q.source);
  ASSERT_NE(probe_p, nullptr);
  ASSERT_NE(probe_q, nullptr);
  EXPECT_DOUBLE_EQ(probe_p->messages_per_second, 40);
  EXPECT_DOUBLE_EQ(probe_q->messages_per_second, 100);
  EXPECT_EQ(probe_q->transport, graph::Transport::kLan);
  EXPECT_DOUBLE_EQ(probe_q->bytes_per_message - probe_p->bytes_per_message, 777);
  for (const auto& c : probe.graph.components) {
    if (c.name == q.source) {
      EXPECT_EQ(c.params.integer("count"), 200);
      EXPECT_DOUBLE_EQ(c.params.number("start_after_s"), 4);
    }
    if (c.name == q.sink) {
      EXPECT_EQ(c.params.text("report"), "/tmp/r/" + q.sink + ".yaml");
    }
  }
  const auto& reader = probe.graph.topics.at("preflight/" + q.source).readers.front();
  ASSERT_TRUE(reader.reliable.has_value());
  EXPECT_FALSE(*reader.reliable) << "the probe keeps the edge's QoS";
}

TEST(Preflight, HealthyHostsPassEveryCheck) {
  Probed g;
  const deploy::ProbeSettings settings;
  const auto rows =
      deploy::evaluate_preflight(g.plan, g.healthy(settings), {{"c", 0.4}}, g.edges, settings, {});
  EXPECT_TRUE(all_ok(rows)) << deploy::format_preflight(rows, false);
  for (const char* check :
       {"ssh", "version", "address", "unique", "clock", "disk", "discovery", "link"}) {
    EXPECT_NE(row(rows, check, ""), nullptr) << check;
  }
  EXPECT_NE(deploy::format_preflight(rows, false).find("preflight: passed"), std::string::npos);
  EXPECT_NE(row(rows, "clock", "c")->detail.find("+0.4 ms to the master (limit 33 ms)"),
            std::string::npos);
}

TEST(Preflight, EachFaultFailsItsOwnRow) {
  Probed g;
  const deploy::ProbeSettings settings;
  const auto& q = g.edges[0].topic == "q" ? g.edges[0] : g.edges[1];
  const auto& p = g.edges[0].topic == "p" ? g.edges[0] : g.edges[1];
  const auto verdict = [&](auto change, std::map<std::string, double> offsets = {{"c", 0.1}}) {
    auto facts = g.healthy(settings);
    change(facts);
    return deploy::evaluate_preflight(g.plan, facts, offsets, g.edges, settings, {});
  };
  const auto failed = [](const std::vector<deploy::PreflightRow>& rows) {
    std::vector<std::string> out;
    for (const auto& r : rows) {
      if (!r.ok) out.push_back(r.check + " " + r.subject);
    }
    return out;
  };
  using Facts = std::map<std::string, std::optional<deploy::HostFacts>>;

  auto rows = verdict([](Facts& f) { f["c"].reset(); });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"ssh c", "discovery c -> m", "link p c -> m",
                                                    "link q c -> m"}));
  EXPECT_EQ(row(rows, "link", "q")->detail, "its writer's host did not answer");

  rows = verdict([](Facts& f) { f["m"]->version = "0.9"; });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"version m"}));
  EXPECT_NE(row(rows, "version", "m")->detail.find("ptgraph 0.9, the plan's is 1.0"),
            std::string::npos);

  rows = verdict([](Facts& f) { f["c"]->current = "releases/old"; });
  EXPECT_NE(row(rows, "version", "c")->detail.find("release releases/old"), std::string::npos);

  rows = verdict([](Facts& f) { f["c"]->addresses = {"10.0.0.9"}; });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"address c"}));

  rows = verdict([](Facts& f) { f["c"]->machine = "box-m"; });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"unique every host"}));
  EXPECT_EQ(row(rows, "unique", "")->detail, "m and c share the machine box-m");

  rows = verdict([](Facts&) {}, {{"c", -40}});
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"clock c"}));
  rows = verdict([](Facts&) {}, {});
  EXPECT_NE(row(rows, "clock", "c")->detail.find("no offset measured"), std::string::npos);
  rows = verdict([](Facts& f) { f["c"]->chrony = {"Leap status     : Not synchronised"}; });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"clock c"}));
  rows = verdict([](Facts& f) { f["m"]->chrony_rc = 1; });
  EXPECT_NE(row(rows, "clock", "m")->detail.find("chrony is not running"), std::string::npos);

  rows = verdict([](Facts& f) { f["m"]->disks[0].free_kb = 1000; });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"disk m"}));

  // Reliable: every message; best effort: 99 %; and the latency limit.
  const auto n_p = std::llround(p.messages_per_second * 2 * 2);
  const auto n_q = std::llround(q.messages_per_second * 2 * 2);
  rows = verdict([&](Facts& f) { f["m"]->reports[p.sink] = Probed::report(n_p - 1, 1, 3); });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"link p c -> m"}));
  rows = verdict([&](Facts& f) { f["m"]->reports[q.sink] = Probed::report(n_q - 1, 1, 3); });
  EXPECT_TRUE(all_ok(rows)) << "one best-effort message lost of " << n_q;
  rows = verdict([&](Facts& f) { f["m"]->reports[q.sink] = Probed::report(n_q / 2, 0, 3); });
  EXPECT_EQ(failed(rows), (std::vector<std::string>{"link q c -> m"}));
  EXPECT_NE(row(rows, "link", "q")->detail.find(std::to_string(n_q - n_q / 2) + " not delivered"),
            std::string::npos)
      << row(rows, "link", "q")->detail;
  rows = verdict([&](Facts& f) { f["m"]->reports[q.sink] = Probed::report(n_q, 0, 250); });
  EXPECT_NE(row(rows, "link", "q")->detail.find("p99 250.0 ms (over 100 ms)"), std::string::npos);
  rows = verdict([&](Facts& f) { f["m"]->reports.clear(); });
  EXPECT_EQ(failed(rows),
            (std::vector<std::string>{"discovery c -> m", "link p c -> m", "link q c -> m"}));
  EXPECT_NE(deploy::format_preflight(rows, false).find("preflight: FAILED, 3 of"),
            std::string::npos);
  EXPECT_NE(deploy::format_preflight(rows, true).find("{\"check\": \"link\", \"subject\": "),
            std::string::npos);
  // A probe graph that stopped early on a host: its rows say how, from its log.
  rows = verdict([&](Facts& f) {
    f["m"]->reports.clear();
    f["c"]->probe_rc = 3;
    f["c"]->probe_log = {"c: started 2 component(s)", "c: failed: no DDS interface 10.0.0.2"};
  });
  EXPECT_EQ(row(rows, "link", "q")->detail,
            "the probe graph on c exited 3: c: failed: no DDS interface 10.0.0.2");
  EXPECT_EQ(row(rows, "discovery", "c")->detail,
            "no probe message arrived: the probe graph on c exited 3: c: failed: no DDS "
            "interface 10.0.0.2");
  rows = verdict([&](Facts& f) {
    f["m"]->reports.clear();
    f["m"]->probe_rc = -1;
  });
  EXPECT_EQ(row(rows, "link", "q")->detail, "the probe graph did not run on m");
}

TEST(Preflight, HostFactsAreReadAsThePlaybookWritesThem) {
  testing::TempDir dir{"ptg_preflight_facts_"};
  std::ofstream(dir.file("c.json"))
      << R"({"machine": "host1", "addresses": ["10.0.0.2"], "version": "1.0",)"
         R"( "current": "releases/1.0-abc", "chrony_rc": 0,)"
         R"( "chrony": ["Leap status     : Normal"],)"
         R"( "disks": [{"dir": "/var/lib/ptgraph/g", "free_kb": 123456}]})";
  std::ofstream(dir.file("c.probe.json"))
      << R"({"rc": 0, "log": ["started"], "reports": {"check_p_c_at_m": "streams: []\n"}})";
  std::string error;
  const auto f = deploy::read_host_facts(dir.file("c.json"), error);
  ASSERT_TRUE(f.has_value()) << error;
  EXPECT_EQ(f->machine, "host1");
  EXPECT_EQ(f->addresses, (std::vector<std::string>{"10.0.0.2"}));
  EXPECT_EQ(f->current, "releases/1.0-abc");
  ASSERT_EQ(f->disks.size(), 1U);
  EXPECT_EQ(f->disks[0].free_kb, 123456U);
  EXPECT_EQ(f->probe_rc, 0);
  EXPECT_EQ(f->reports.at("check_p_c_at_m"), "streams: []\n");
  EXPECT_FALSE(deploy::read_host_facts(dir.file("absent.json"), error).has_value());
  std::ofstream(dir.file("bad.json")) << "{\"machine\": [";
  EXPECT_FALSE(deploy::read_host_facts(dir.file("bad.json"), error).has_value());
  EXPECT_NE(error.find("bad.json"), std::string::npos) << error;
}

}  // namespace
}  // namespace ptg
