// `ptgraph schema` checked by an independent JSON Schema validator (ajv-cli, from the npm
// registry; tools/test installs it into build/npm): every example graph passes, every invalid
// graph whose fault is in one value fails. Faults that tie values together pass the schema and
// are caught by `ptgraph validate` alone (listed below, with the reason).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/process/child_process.hpp"
#include "graph/schema/schema.hpp"
#include "tests/support/files.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

fs::path ajv_path() {
  if (const char* env = std::getenv("PTG_AJV")) return env;
  return fs::path(PTG_SOURCE_DIR) / "build/npm/node_modules/.bin/ajv";
}

class Schema : public ::testing::Test {
 protected:
  void SetUp() override {
    if (access(ajv_path().c_str(), X_OK) != 0) {
      GTEST_SKIP() << "ajv-cli not found at " << ajv_path()
                   << ": Node.js and npm are needed; tools/test installs ajv-cli with npm";
    }
    fs::current_path(PTG_SOURCE_DIR);
    dir_ = fs::temp_directory_path() / ("ptg_schema_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "graph.schema.json")
        << graph::graph_json_schema(component::builtin_registry());
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  // ajv validating `data` (a file, or a glob ajv expands) against the schema, output to `log`.
  graph::ChildProcess start_ajv(const std::string& data, const fs::path& log) {
    return graph::ChildProcess({.executable = ajv_path().string(),
                                .args = {"validate", "--spec=draft2020", "--strict=false", "-s",
                                         (dir_ / "graph.schema.json").string(), "-d", data},
                                .output = log});
  }

  // ajv's exit status: 0 valid, else invalid (or unreadable YAML).
  int ajv(const fs::path& graph) {
    auto p = start_ajv(graph.string(), dir_ / "ajv.log");
    return p.wait_for(std::chrono::seconds(60)).value_or(-1);
  }

  // One ajv run over every file `glob` matches: "FILE valid" or "FILE invalid" for each, by
  // FILE as ajv prints it (the glob's own spelling).
  std::map<std::string, bool> ajv_all(const std::string& glob) {
    auto p = start_ajv(glob, dir_ / "ajv_all.log");
    static_cast<void>(p.wait_for(std::chrono::seconds(120)));
    std::ifstream log(dir_ / "ajv_all.log");
    std::map<std::string, bool> verdicts;
    for (std::string line; std::getline(log, line);) {
      for (const std::string verdict : {" valid", " invalid"}) {
        if (line.size() > verdict.size() && line.ends_with(verdict)) {
          verdicts[line.substr(0, line.size() - verdict.size())] = verdict == " valid";
        }
      }
    }
    return verdicts;
  }

  fs::path dir_;
};

// Valid per value, invalid as a whole: only the validator can see these.
const std::set<std::string> kBeyondJsonSchema = {
    "cycle_without_feedback",  // a path through several components
    "duplicate_names",         // a replicated name meeting a plain one
    "forbidden_crossing",      // placement of two components and a type
    "host_not_declared",       // a value that must be among other values
    "include_cycle",           // other files
    "include_cycle_overlay",   // other files
    "lan_budget_exceeded",     // traffic summed over the graph
    "two_types_on_topic",      // two bindings compared
    "two_writers",             // two bindings compared
    "bad_calibration",         // other files
    "conflicting_include",     // other files
    "relay_over_budget",       // traffic summed over the graph
};

// One ajv run over every example (a file ajv cannot read ends the run: the file says it).
TEST_F(Schema, AcceptsEveryExampleGraph) {
  const auto verdicts = ajv_all("configs/graphs/*.yaml");
  int examples = 0;
  for (const auto& e : fs::directory_iterator("configs/graphs")) {
    if (e.path().extension() != ".yaml") continue;
    ++examples;
    const auto it = verdicts.find(e.path().string());
    ASSERT_NE(it, verdicts.end()) << "ajv gave no verdict on " << e.path() << ":\n"
                                  << testing::read_text(dir_ / "ajv_all.log");
    EXPECT_TRUE(it->second) << e.path() << ":\n" << testing::read_text(dir_ / "ajv_all.log");
  }
  EXPECT_GE(examples, 10);
}

TEST_F(Schema, RejectsEveryInvalidGraphWhoseFaultIsInOneValue) {
  int rejected = 0;
  for (const auto& e : fs::directory_iterator("configs/invalid")) {
    if (e.path().extension() != ".yaml") continue;
    const auto name = e.path().stem().string();
    const int status = ajv(e.path());
    if (kBeyondJsonSchema.contains(name)) {
      EXPECT_EQ(status, 0) << name << ": the schema rejects it now; move it out of the list";
    } else {
      EXPECT_NE(status, 0) << name << " passed the schema";
      ++rejected;
    }
  }
  EXPECT_GE(rejected, 12);
}

// One valid graph and single-value changes of it, each a rule of one value (a type, a range, a
// choice, a name's pattern, a list's uniqueness): `ptgraph validate` and the schema give the
// same verdict on each, whichever it is.
TEST_F(Schema, ValidateAndTheSchemaAgreeOnEverySingleValueRule) {
  const std::string base = R"(graph: agree
dds: { domain: 3 }
hosts: [master, client1]
lan: { budget_mbps: 50, forbid: [PointCloud] }
replicate:
  - count: 2
    start: 1
    components:
      source{i}:
        type: util.probe_source
        host: client1
        params: { rate_hz: 5, payload_bytes: 10 }
        outputs: { probes: "probes{i}" }
components:
  sink1:
    type: util.probe_sink
    host: master
    params: { report: "" }
    inputs: { probes: { topic: probes1, reliable: true, depth: 4, drop: oldest } }
  sink2: { type: util.probe_sink, host: master, restart: on-failure, inputs: { probes: probes2 } }
)";
  struct Change {
    std::string from;
    std::string to;
  };
  const std::vector<Change> changes = {
      {"", ""},  // the base itself
      {"domain: 3", "domain: \"3\""},
      {"domain: 3", "domain: 233"},
      {"domain: 3", "domain: -1"},
      {"domain: 3", "domain: 3.5"},
      {"domain: 3", "domain: true"},
      {"domain: 3", "domain: 3.0"},
      {"count: 2", "count: \"2\""},
      {"count: 2", "count: 0"},
      {"count: 2", "count: 1025"},
      {"count: 2", "count: +2"},
      {"start: 1", "start: \"1\""},
      {"rate_hz: 5", "rate_hz: \"5\""},
      {"rate_hz: 5", "rate_hz: fast"},
      {"rate_hz: 5", "rate_hz: 0"},
      {"rate_hz: 5", "rate_hz: true"},
      {"rate_hz: 5", "rate_hz: 5.5"},
      {"rate_hz: 5", "rate_hz: 0x10"},
      {"payload_bytes: 10", "payload_bytes: 10.5"},
      {"report: \"\"", "report: 5"},
      {"report: \"\"", "report: true"},
      {"report: \"\"", "report: ~"},
      {"report: \"\"", "report: out.yaml"},
      {"host: master", "host: 7"},
      {"host: master", "host: \"mas ter\""},
      {"host: master", "host: \"\""},
      {"host: client1", "host: \"client{i} \""},
      {"hosts: [master, client1]", "hosts: [master, client1, client1]"},
      {"hosts: [master, client1]", "hosts: [master, client1, 1]"},
      {"probes: probes2 }", "probes: \"probes 2\" }"},
      {"probes: probes2 }", "probes: /probes2 }"},
      {"probes: probes2 }", "probes: probes2/ }"},
      {"probes: probes2 }", "probes: a//b }"},
      {"probes: probes2 }", "probes: \"\" }"},
      {"probes: probes2 }", "probes: 7 }"},
      {"probes: probes2 }", "probes: kinect-1.depth/raw_2 }"},
      {"\"probes{i}\"", "\"probes {i}\""},
      {"reliable: true", "reliable: \"true\""},
      {"reliable: true", "reliable: yes"},
      {"reliable: true", "reliable: True"},
      {"depth: 4", "depth: 0"},
      {"depth: 4", "depth: \"4\""},
      {"depth: 4", "depth: 4.0"},
      {"drop: oldest", "drop: latest"},
      {"restart: on-failure", "restart: always"},
      {"budget_mbps: 50", "budget_mbps: 0"},
      {"budget_mbps: 50", "budget_mbps: \"50\""},
      {"budget_mbps: 50", "budget_mbps: 1e2"},
      {"forbid: [PointCloud]", "forbid: [Pointcloud]"},
      {"graph: agree", "graph: 42"},
      {"graph: agree", "graph: \"\""},
      {"sink2:", "\"sink 2\":"},
      {"sink2:", "sink/2:"},
      {"sink2:", "sensor_süd:"},
      {"source{i}:", "\"source {i}\":"},
      {"type: util.probe_sink", "type: util.probe_sinc"},
  };
  const fs::path dir = dir_ / "agree";
  fs::create_directories(dir);
  std::map<std::string, std::pair<std::string, bool>> cases;  // file -> change, validate's verdict
  for (std::size_t i = 0; i < changes.size(); ++i) {
    std::string text = base;
    if (!changes[i].from.empty()) {
      const auto at = text.find(changes[i].from);
      ASSERT_NE(at, std::string::npos) << changes[i].from;
      text.replace(at, changes[i].from.size(), changes[i].to);
    }
    const auto file = dir / ("case" + std::to_string(i) + ".yaml");
    std::ofstream(file) << text;
    const auto checked = graph::check_graph_file(file, component::builtin_registry());
    cases[file.string()] = {changes[i].from + " -> " + changes[i].to,
                            !checked.diagnostics.has_errors()};
  }
  const auto schema = ajv_all((dir / "*.yaml").string());
  int valid = 0;
  for (const auto& [file, c] : cases) {
    ASSERT_TRUE(schema.contains(file)) << "ajv said nothing of " << file;
    EXPECT_EQ(c.second, schema.at(file))
        << c.first << ": validate says " << (c.second ? "valid" : "invalid") << ", the schema "
        << (schema.at(file) ? "valid" : "invalid");
    valid += c.second ? 1 : 0;
  }
  std::printf("validate and the schema on %zu single-value variants: %d valid, %zu invalid\n",
              cases.size(), valid, cases.size() - static_cast<std::size_t>(valid));
  // Both verdicts occur: the base and the harmless spellings pass, the mistakes do not.
  EXPECT_GE(valid, 8);
  EXPECT_GE(static_cast<int>(cases.size()) - valid, 30);
}

}  // namespace
}  // namespace ptg
