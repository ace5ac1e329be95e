// Every example graph (configs/graphs/, configs/demo.yaml) builds each of its components through
// its contract's factory on the harness, with the graph's own params: a param or port that an
// adapter names differently from its contract fails here, for every component the examples use,
// and every runnable type is used by at least one example or by a component test listed below.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "graph/harness/graph_harness.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

// Runnable types no example graph uses, and the test that builds and runs each.
const std::set<std::string> kBuiltByTheirOwnTests = {
    "source.images",   // components_source_test
    "source.openni2",  // components_openni2_test (without a device: refuses to start, tested)
    "source.pcd",      // components_source_test
    "source.replay",   // components_record_replay_test
};

class EveryComponent : public ::testing::Test {
 protected:
  // The graphs' params name files relative to the repository root, and their recorders write
  // under report/: run where configs/ is the repository's and report/ is the test's own.
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_every_component_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    fs::create_directory_symlink(fs::path(PTG_SOURCE_DIR) / "configs", dir_ / "configs");
    previous_ = fs::current_path();
    fs::current_path(dir_);
  }
  void TearDown() override {
    fs::current_path(previous_);
    fs::remove_all(dir_);
  }

  fs::path dir_;
  fs::path previous_;
};

TEST_F(EveryComponent, BuildsFromTheExampleGraphsAndEveryRunnableTypeIsCovered) {
  std::vector<fs::path> files = {"configs/demo.yaml"};
  for (const auto& e : fs::directory_iterator("configs/graphs")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::set<std::string> built_types;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const auto checked = graph::check_graph_file(file, component::builtin_registry());
    ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
    std::vector<const graph::ResolvedComponent*> runnable;
    for (const auto& c : checked.graph.components) {
      if (c.contract->runnable()) runnable.push_back(&c);
    }
    // A graph with a contract-only type (safety.distance) cannot run; the coverage check below
    // says whether its other types are built by another example.
    if (runnable.size() != checked.graph.components.size()) continue;
    harness::GraphHarness h(checked.graph);
    h.build();
    for (const auto* c : runnable) {
      EXPECT_TRUE(h.built(c->name)) << c->name << " (" << c->type << ")\n" << h.log();
      built_types.insert(c->type);
    }
  }
  for (const auto& c : component::builtin_registry().contracts()) {
    if (!c.runnable() || c.type().starts_with("test.")) continue;
    EXPECT_TRUE(built_types.contains(c.type()) || kBuiltByTheirOwnTests.contains(c.type()))
        << c.type() << " is used by no example graph: add it to one, or name its test above";
  }
}

}  // namespace
}  // namespace ptg
