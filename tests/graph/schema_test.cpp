// `ptgraph schema` checked by an independent JSON Schema validator (ajv-cli, from the npm
// registry; tools/test installs it into build/npm): every example graph passes, every invalid
// graph whose fault is in one value fails. Faults that tie values together pass the schema and
// are caught by `ptgraph validate` alone (listed below, with the reason).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "components/api/registry.hpp"
#include "graph/process/child_process.hpp"
#include "graph/schema/schema.hpp"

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

  // ajv's exit status: 0 valid, else invalid (or unreadable YAML).
  int ajv(const fs::path& graph) {
    graph::ChildProcess p({.executable = ajv_path().string(),
                           .args = {"validate", "--spec=draft2020", "--strict=false", "-s",
                                    (dir_ / "graph.schema.json").string(), "-d", graph.string()},
                           .output = dir_ / "ajv.log"});
    return p.wait_for(std::chrono::seconds(60)).value_or(-1);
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
};

TEST_F(Schema, AcceptsEveryExampleGraph) {
  for (const auto& e : fs::directory_iterator("configs/graphs")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_EQ(ajv(e.path()), 0) << e.path();
  }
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

}  // namespace
}  // namespace ptg
