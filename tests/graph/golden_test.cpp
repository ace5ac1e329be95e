// Golden tests: every graph in configs/invalid/ gives exactly the diagnostics in its .expected
// file (line, column, key, message, hint); every graph in configs/graphs/ is valid.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/api/registry.hpp"
#include "graph/check.hpp"
#include "tests/support/files.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

// Diagnostics name files as given, relative to the repository root.
class Golden : public ::testing::Test {
 protected:
  void SetUp() override { fs::current_path(PTG_SOURCE_DIR); }
};

std::vector<fs::path> yaml_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") files.push_back(fs::relative(e.path(), PTG_SOURCE_DIR));
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST_F(Golden, EveryInvalidGraphGivesItsExpectedDiagnostics) {
  const auto files = yaml_files("configs/invalid");
  ASSERT_GE(files.size(), 20U);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    auto expected_file = file;
    expected_file.replace_extension(".expected");
    ASSERT_TRUE(fs::exists(expected_file)) << "no " << expected_file;
    const auto checked = graph::check_graph_file(file, component::builtin_registry());
    EXPECT_TRUE(checked.diagnostics.has_errors()) << "an invalid graph validated";
    EXPECT_EQ(checked.diagnostics.format(), testing::read_text(expected_file));
  }
}

TEST_F(Golden, EveryExampleGraphIsValid) {
  const auto files = yaml_files("configs/graphs");
  ASSERT_GE(files.size(), 2U);
  for (const auto& file : files) {
    const auto checked = graph::check_graph_file(file, component::builtin_registry());
    EXPECT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  }
}

// The error classes of graph validation, each covered by at least one golden file.
TEST_F(Golden, EveryErrorClassHasAGoldenFile) {
  for (const char* name : {"unknown_top_level_key",
                           "unknown_component_type",
                           "unknown_param",
                           "mistyped_param",
                           "out_of_range_param",
                           "param_not_among_choices",
                           "missing_required_param",
                           "unknown_port",
                           "required_input_unconnected",
                           "two_writers",
                           "two_types_on_topic",
                           "host_not_declared",
                           "component_without_host",
                           "duplicate_names",
                           "include_cycle",
                           "cycle_without_feedback",
                           "forbidden_crossing",
                           "lan_budget_exceeded",
                           "duplicate_key",
                           "tab_indentation",
                           "truncated",
                           "qos_mismatch",
                           "alias_bomb",
                           "second_document",
                           "text_after_end",
                           "indented_first_line",
                           "conflicting_include",
                           "quoted_number",
                           "number_as_name",
                           "bad_topic_name",
                           "relay_over_budget",
                           "error_in_alias_copy"}) {
    EXPECT_TRUE(fs::exists(fs::path("configs/invalid") / (std::string(name) + ".yaml"))) << name;
  }
}

TEST_F(Golden, DemoPlanKeepsCloudsOnTheirHosts) {
  const auto checked =
      graph::check_graph_file("configs/graphs/demo.yaml", component::builtin_registry());
  ASSERT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
  for (const auto& t : checked.plan.topics) {
    if (t.type == "PointCloud") {
      EXPECT_EQ(t.transport, graph::Transport::kInProcess) << t.topic;
      EXPECT_GT(t.mbit_per_second, 1000.0) << "640x480 xyz+rgb at 30 fps";
    }
    if (t.topic == "detections") {
      EXPECT_EQ(t.transport, graph::Transport::kLan);
      EXPECT_EQ(t.writer_hosts, (std::vector<std::string>{"client1", "client2"}));
      EXPECT_EQ(t.reader_hosts, (std::vector<std::string>{"master"}));
      EXPECT_DOUBLE_EQ(t.messages_per_second, 60.0) << "two detectors, one message per cloud";
    }
  }
  ASSERT_EQ(checked.plan.links.size(), 2U);
  EXPECT_LT(checked.plan.lan_mbit_per_second, 2.0);
}

}  // namespace
}  // namespace ptg
