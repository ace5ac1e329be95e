// `ptgraph validate` and `plan` as a user runs them: exit status 0 valid, 2 invalid, 1 usage.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "graph/process/child_process.hpp"
#include "tests/support/files.hpp"
#include "tests/support/run_program.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

testing::ProgramRun ptgraph(std::vector<std::string> args) {
  return testing::run_program(PTG_PTGRAPH, std::move(args));
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { fs::current_path(PTG_SOURCE_DIR); }
};

TEST_F(Cli, ValidGraphExitsZeroWithASummary) {
  const auto r = ptgraph({"validate", "configs/graphs/demo.yaml"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("configs/graphs/demo.yaml: valid: 6 components on 3 hosts"),
            std::string::npos)
      << r.output;
}

TEST_F(Cli, InvalidGraphExitsTwoWithEveryError) {
  const auto r = ptgraph({"validate", "configs/invalid/mistyped_param.yaml"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("7:24: error: components.tracker.params.rate_hz"), std::string::npos);
  EXPECT_NE(r.output.find("7:42: error: components.tracker.params.max_tracks"), std::string::npos);
  EXPECT_NE(r.output.find("invalid: 2 error(s), 1 warning(s)"), std::string::npos) << r.output;
}

TEST_F(Cli, UsageErrorsExitOne) {
  EXPECT_EQ(ptgraph({"validate"}).status, 1);
  EXPECT_EQ(ptgraph({"validate", "configs/graphs/no_such_graph.yaml"}).status, 1);
  EXPECT_EQ(ptgraph({"validate", "configs"}).status, 1);
  EXPECT_EQ(ptgraph({"plan", "configs/graphs/demo.yaml", "extra"}).status, 1);
  EXPECT_EQ(ptgraph({"components", "--bogus"}).status, 1);
}

// Malformed options name the command, the option and what it expects; integers are integers.
TEST_F(Cli, MalformedOptionsSayWhatIsExpected) {
  const auto fraction = ptgraph({"run", "configs/graphs/demo.yaml", "--local", "--threads", "2.5"});
  EXPECT_EQ(fraction.status, 1);
  EXPECT_NE(fraction.output.find("ptgraph: run: --threads: expected an integer in 1..256, got "
                                 "'2.5'\nTry 'ptgraph run --help'."),
            std::string::npos)
      << fraction.output;
  const auto typo = ptgraph({"status", "configs/graphs/demo.yaml", "--wiat", "1"});
  EXPECT_EQ(typo.status, 1);
  EXPECT_NE(typo.output.find("status: unknown option '--wiat'; did you mean '--wait'?"),
            std::string::npos)
      << typo.output;
  const auto origin =
      ptgraph({"run", "configs/graphs/demo.yaml", "--local", "--clock-origin", "1.5e18"});
  EXPECT_EQ(origin.status, 1);
  EXPECT_NE(origin.output.find("--clock-origin: expected an integer, got '1.5e18'"),
            std::string::npos)
      << origin.output;
  const auto command = ptgraph({"valdate", "configs/graphs/demo.yaml"});
  EXPECT_EQ(command.status, 1);
  EXPECT_NE(command.output.find("unknown command 'valdate'; did you mean 'validate'?"),
            std::string::npos)
      << command.output;
}

TEST_F(Cli, EveryCommandHasItsOwnPage) {
  const auto page = ptgraph({"run", "--help"});
  EXPECT_EQ(page.status, 0);
  EXPECT_NE(page.output.find("NAME\n    ptgraph run - "), std::string::npos) << page.output;
  EXPECT_NE(page.output.find("\n    --threads N        worker threads; N in 1..256, default one "
                             "per core\n"),
            std::string::npos)
      << page.output;
  EXPECT_NE(page.output.find("\nEXIT STATUS\n    0   success"), std::string::npos);
}

TEST_F(Cli, PlanJsonNamesEveryTopic) {
  const auto r = ptgraph({"plan", "configs/graphs/demo.yaml", "--json"});
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* topic : {"\"detections\"", "\"kinect1/points\"", "\"tracks\""}) {
    EXPECT_NE(r.output.find(std::string("{\"topic\": ") + topic), std::string::npos) << topic;
  }
  EXPECT_NE(r.output.find("\"budget_mbit_per_second\": 100"), std::string::npos);
}

TEST_F(Cli, ComponentsShowsWhatIsNotRunnable) {
  const auto r = ptgraph({"components"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("safety.distance  (not runnable: the safety monitor is not built yet)"),
            std::string::npos)
      << r.output.substr(0, 2000);
  const auto md = ptgraph({"components", "--markdown"});
  EXPECT_NE(md.output.find("### `detector.ground_based`"), std::string::npos);
  EXPECT_NE(md.output.find("| param | `voxel_m` | double | `0.06` | m | 0.01..0.5 |"),
            std::string::npos)
      << md.output.substr(0, 2000);
}

TEST_F(Cli, RunRefusesContractOnlyComponentsByName) {
  const auto r = ptgraph({"run", "configs/graphs/or_supervision.yaml", "--host", "master"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot run components.safety (safety.distance): the safety monitor "
                          "is not built yet"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("components.tracker"), std::string::npos) << "tracker is on master";
  EXPECT_EQ(ptgraph({"run", "configs/graphs/demo.yaml"}).status, 1);
  EXPECT_EQ(ptgraph({"run", "configs/graphs/demo.yaml", "--host", "nowhere"}).status, 1);
}

TEST_F(Cli, DotDrawsHostsAsClustersAndForbiddenEdgesRed) {
  const auto dot = ptgraph({"dot", "configs/invalid/forbidden_crossing.yaml"});
  EXPECT_EQ(dot.status, 2) << "an invalid graph is drawn, and still invalid";
  EXPECT_NE(dot.output.find("subgraph \"cluster_client1\""), std::string::npos) << dot.output;
  EXPECT_NE(dot.output.find("\"kinect1\" -> \"detector1\" [label=\"kinect1/points\\nPointCloud, "
                            "1106 Mbit/s\", color=red"),
            std::string::npos)
      << dot.output;
  if (access("/usr/bin/dot", X_OK) != 0) GTEST_SKIP() << "Graphviz is not installed";
  const auto svg = ptgraph({"dot", "configs/graphs/or_supervision.yaml", "--svg"});
  EXPECT_EQ(svg.status, 0) << svg.output.substr(0, 500);
  EXPECT_NE(svg.output.find("<svg"), std::string::npos);
  for (const char* host : {"master", "client1", "tof6", "marker"}) {
    EXPECT_NE(svg.output.find(std::string("<title>cluster_") + host + "</title>"),
              std::string::npos)
        << host;
  }
}

}  // namespace
}  // namespace ptg
