// Graph files as users write and combine them by hand: included rig files, streams routed through
// pass-through components, names and values the schema would refuse, positions in characters.
// Each case is one a user met: the graph validated where it should not, or the other way round.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/loader/loader.hpp"
#include "graph/plan/planner.hpp"
#include "graph/validate/validator.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

// `text` (diagnostics) holds `part`; on failure both are shown.
void expect_in(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "no\n  " << part << "\nin\n" << text;
}

class GraphFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::current_path(PTG_SOURCE_DIR);
    dir_ = fs::temp_directory_path() / ("ptg_graph_files_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  graph::CheckedGraph check(const std::string& name, const std::string& text) const {
    return graph::check_graph_file(write(name, text), component::builtin_registry());
  }
  std::string at(const std::string& name, int line, int column) const {
    return (dir_ / name).string() + ":" + std::to_string(line) + ":" + std::to_string(column);
  }

  fs::path dir_;
};

constexpr const char* kRig = R"(graph: rig
hosts: [master, client1]
dds: { domain: 5 }
components:
  cam1:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/doorway.yaml, camera: kinect1 }
    outputs: { depth: kinect1/depth }
)";

TEST_F(GraphFiles, AGraphIncludingARigMergesWhatBothDeclareAlike) {
  write("rig.yaml", kRig);
  const auto alone = graph::check_graph_file(dir_ / "rig.yaml", component::builtin_registry());
  ASSERT_FALSE(alone.diagnostics.has_errors()) << alone.diagnostics.format();
  const auto both = check("top.yaml", R"(graph: doorway
include: rig.yaml
hosts: [master]
dds: { domain: 5 }
components:
  cam1:
    type: sim.rgbd
    host: client1
    params: { scenario: configs/scenarios/doorway.yaml, camera: kinect1 }
    outputs: { depth: kinect1/depth }
  heads:
    type: detector.topview_heads
    host: client1
    inputs: { depth: kinect1/depth }
    outputs: { detections: { topic: heads, external: true } }
)");
  EXPECT_FALSE(both.diagnostics.has_errors()) << both.diagnostics.format();
  EXPECT_EQ(both.graph.name, "doorway") << "the including file names the graph";
  EXPECT_EQ(both.graph.hosts, (std::vector<std::string>{"master", "client1"}));
  EXPECT_EQ(both.graph.components.size(), 2U);
  EXPECT_EQ(both.graph.domain, 5);
}

TEST_F(GraphFiles, DeclarationsThatDisagreeAreErrorsNamingBothPlaces) {
  write("rig.yaml", kRig);
  const auto both = check("top.yaml", R"(graph: doorway
include: rig.yaml
dds: { domain: 6 }
components:
  cam1:
    type: sim.rgbd
    host: master
    params: { scenario: configs/scenarios/doorway.yaml, camera: kinect1 }
    outputs: { depth: kinect1/depth }
)");
  const auto text = both.diagnostics.format();
  expect_in(text, at("top.yaml", 3, 16) +
                      ": error: dds.domain: the graph's files disagree: 6 here, 5 at " +
                      at("rig.yaml", 3, 16));
  expect_in(text, at("top.yaml", 5, 3) + ": error: components.cam1: component 'cam1' is " +
                      "declared differently at " + at("rig.yaml", 5, 3) +
                      ": host client1 there, master here");
  EXPECT_EQ(both.diagnostics.errors(), 2U) << text;
}

// 1000 probes a second of 1 MB each, written on client1 and read on master: straight, or through
// two relays on client1. The LAN carries the same either way.
std::string probe_graph(bool through_relays, const std::string& lan) {
  std::string g = "graph: probes\nhosts: [master, client1]\n" + lan +
                  "components:\n"
                  "  source:\n"
                  "    type: util.probe_source\n"
                  "    host: client1\n"
                  "    params: { rate_hz: 1000, payload_bytes: 1000000 }\n"
                  "    outputs: { probes: probes }\n";
  if (through_relays) {
    g +=
        "  relay1: { type: util.relay, host: client1, inputs: { in: probes }, outputs: { out: r1 } "
        "}\n"
        "  relay2: { type: util.relay, host: client1, inputs: { in: r1 }, outputs: { out: r2 } "
        "}\n";
  }
  g += "  sink:\n"
       "    type: util.probe_sink\n"
       "    host: master\n"
       "    inputs: { probes: " +
       std::string(through_relays ? "r2" : "probes") + " }\n";
  return g;
}

TEST_F(GraphFiles, AStreamThroughPassThroughComponentsKeepsItsTraffic) {
  const auto direct = check("direct.yaml", probe_graph(false, ""));
  const auto relayed = check("relayed.yaml", probe_graph(true, ""));
  EXPECT_GT(direct.plan.lan_mbit_per_second, 8000);
  EXPECT_NEAR(relayed.plan.lan_mbit_per_second, direct.plan.lan_mbit_per_second, 1e-6);
  ASSERT_TRUE(relayed.diagnostics.has_errors()) << "8 Gbit/s over a 100 Mbit/s LAN validated";
  // The error stands at the reader of the crossing stream, and names the default budget.
  const auto text = relayed.diagnostics.format();
  expect_in(text, at("relayed.yaml", 14, 23) +
                      ": error: components.sink.inputs.probes: the "
                      "LAN carries an estimated 8002 Mbit/s, over "
                      "the budget of 100 Mbit/s (the default; set "
                      "lan.budget_mbps in " +
                      (dir_ / "relayed.yaml").string() + ":1)");
  expect_in(text, "topic 'r2' (8002 Mbit/s) from relay2 on client1 to sink on master");
}

TEST_F(GraphFiles, AGivenBudgetIsNamedWhereItIsGiven) {
  const auto g = check("budget.yaml", probe_graph(true, "lan: { budget_mbps: 900 }\n"));
  expect_in(g.diagnostics.format(),
            "over the budget of 900 Mbit/s (lan.budget_mbps at " + at("budget.yaml", 3, 21) + ")");
}

// A loop through two inputs, one declared feedback: the planner counts the feedback input with
// what its writers send while the loop is open.
TEST_F(GraphFiles, AFeedbackInputCountsTheLoopsOpenTraffic) {
  using namespace component;
  Registry registry;
  for (const auto& c : builtin_registry().contracts()) {
    if (c.type().starts_with("util.")) registry.add(c);
  }
  constexpr In<msg::Probe> kA{"a"};
  constexpr In<msg::Probe> kB{"b"};
  constexpr Out<msg::Probe> kOut{"out"};
  registry.add(Contract("test.merge", "both inputs, passed on")
                   .input(kA, "a stream")
                   .input(kB, "another stream")
                   .output(
                       kOut,
                       [](const Params&, const InputTraffic& inputs) {
                         double bytes = 0;
                         double rate = 0;
                         for (const auto& [port, t] : inputs) {
                           bytes += t.bytes_per_message * t.messages_per_second;
                           rate += t.messages_per_second;
                         }
                         return Traffic{rate > 0 ? bytes / rate : 0, rate};
                       },
                       "every message of a and b"));
  files::Diagnostics d;
  const auto doc = graph::load_graph_text(R"(graph: loop
hosts: [master, client1]
components:
  source: { type: util.probe_source, host: client1, params: { rate_hz: 10, payload_bytes: 1000 },
            outputs: { probes: probes } }
  merge: { type: test.merge, host: client1,
           inputs: { a: probes, b: { topic: back, feedback: true } }, outputs: { out: merged } }
  back: { type: util.relay, host: client1, inputs: { in: merged }, outputs: { out: back } }
  sink: { type: util.probe_sink, host: master, inputs: { probes: merged } }
)",
                                          "loop.yaml", d);
  const auto g = graph::validate(doc, registry, d);
  const auto plan = graph::make_plan(g, d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  const auto merged = std::find_if(plan.topics.begin(), plan.topics.end(),
                                   [](const auto& t) { return t.topic == "merged"; });
  ASSERT_NE(merged, plan.topics.end());
  // 10 probes a second from the source, and the same 10 once more around the loop.
  EXPECT_DOUBLE_EQ(merged->messages_per_second, 20);
}

TEST_F(GraphFiles, NamesAndSingleValuesFollowTheSchemasRules) {
  struct Case {
    std::string line;  // replaces the sink's input binding
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"inputs: { probes: \"probe s\" }", "topic name 'probe s' has a space at byte 6"},
      {"inputs: { probes: \"\" }", "topic name '' is empty"},
      {"inputs: { probes: /probes }", "topic name '/probes' starts with '/'"},
      {"inputs: { probes: probes/ }", "topic name 'probes/' ends with '/'"},
      {"inputs: { probes: a//b }", "topic name 'a//b' has an empty segment '//' at byte 2"},
      {"inputs: { probes: { topic: probes, reliable: \"true\" } }",
       "expected true or false, got the string \"true\""},
      {"inputs: { probes: { topic: probes, depth: \"3\" } }",
       "expected an integer, got the string \"3\""},
      {"inputs: { probes: 7 }", "expected a name, got an integer '7'"},
      {"params: { report: 5 }", "expected a string, got an integer '5'"},
      {"params: { report: }", "expected a string, got nothing (the value is missing)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    const auto g = check("values.yaml",
                         "graph: values\nhosts: [master]\ncomponents:\n"
                         "  source: { type: util.probe_source, host: master, "
                         "outputs: { probes: probes } }\n"
                         "  sink: { type: util.probe_sink, host: master, " +
                             c.line + " }\n");
    expect_in(g.diagnostics.format(), c.expected);
  }
  const auto g = check("hosts.yaml",
                       "graph: values\nhosts: [master, 7, idle]\ndds: { domain: \"42\" }\n"
                       "replicate:\n  - { count: \"2\", components: {} }\ncomponents:\n"
                       "  s: { type: util.probe_source, host: master, outputs: { probes: p } }\n");
  const auto text = g.diagnostics.format();
  expect_in(text, at("hosts.yaml", 2, 17) +
                      ": error: hosts: expected a name, got an integer "
                      "'7'");
  expect_in(text, at("hosts.yaml", 2, 20) + ": warning: hosts: host 'idle' runs no component");
  expect_in(text, at("hosts.yaml", 3, 16) +
                      ": error: dds.domain: expected an integer, got the string \"42\"");
  expect_in(text, "replicate[0].count: expected an integer, got the string \"2\"");
}

TEST_F(GraphFiles, PositionsCountCharactersAndAliasesPointAtTheCopy) {
  const auto g = check("places.yaml", R"(graph: places
hosts: [master]
components:
  kämera_süd: &probe { type: util.probe_source, host: master, params: { rate_hz: fast } }
  kopie: *probe
  größe: { type: util.probe_sink, host: master, inputs: { probes: "a b" } }
)");
  const auto text = g.diagnostics.format();
  // The original's error at its own line; the copy's at the alias, not at the original's.
  expect_in(text, at("places.yaml", 4, 82) + ": error: components.kämera_süd.params.rate_hz");
  expect_in(text, at("places.yaml", 5, 10) + ": error: components.kopie.params.rate_hz");
  // "größe" is 5 characters, 7 bytes: the topic starts at character 67.
  expect_in(text, at("places.yaml", 6, 67) +
                      ": error: components.größe.inputs.probes: topic "
                      "name 'a b'");
}

}  // namespace
}  // namespace ptg
