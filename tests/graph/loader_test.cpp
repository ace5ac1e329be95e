// The graph loader on what users really write (anchors, includes, replicate) and on garbage:
// one clear error each, never a crash. Also run under ASan (label sanitize).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "graph/loader/loader.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

graph::GraphDocument load(const std::string& text, files::Diagnostics& d) {
  return graph::load_graph_text(text, "test.yaml", d);
}

std::string errors_of(const std::string& text) {
  files::Diagnostics d;
  load(text, d);
  return d.format();
}

TEST(Loader, ReadsEverySectionWithLocations) {
  files::Diagnostics d;
  const auto doc = load(
      "graph: g\n"
      "dds: { domain: 7 }\n"
      "hosts: [master, client1]\n"
      "lan: { budget_mbps: 50, forbid: [Image], max_clock_offset_ms: 20 }\n"
      "components:\n"
      "  tracker:\n"
      "    type: tracker.people\n"
      "    host: master\n"
      "    params: { rate_hz: 15, association: \"greedy\" }\n"
      "    inputs:\n"
      "      detections: { topic: dets, feedback: true }\n"
      "    outputs: { tracks: tracks }\n",
      d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  EXPECT_EQ(doc.name->value, "g");
  EXPECT_EQ(doc.domain.value, 7);
  ASSERT_EQ(doc.hosts.size(), 2U);
  EXPECT_EQ(doc.hosts[1].where.line, 3);
  EXPECT_EQ(doc.hosts[1].where.column, 17);
  EXPECT_DOUBLE_EQ(doc.lan_budget_mbps->value, 50);
  EXPECT_DOUBLE_EQ(doc.lan_max_clock_offset_ms->value, 20);
  EXPECT_EQ(doc.lan_max_clock_offset_ms->where.column, 63);
  ASSERT_EQ(doc.components.size(), 1U);
  const auto& c = doc.components[0];
  EXPECT_EQ(c.type.value, "tracker.people");
  EXPECT_EQ(c.type.where.line, 7);
  EXPECT_EQ(c.type.where.column, 11);
  ASSERT_EQ(c.params.size(), 2U);
  EXPECT_EQ(c.params[0].kind, files::ScalarKind::kInteger);
  EXPECT_EQ(c.params[1].kind, files::ScalarKind::kString);
  ASSERT_EQ(c.inputs.size(), 1U);
  EXPECT_EQ(c.inputs[0].topic, "dets");
  EXPECT_TRUE(c.inputs[0].feedback);
  EXPECT_EQ(c.outputs[0].topic, "tracks");
}

TEST(Loader, InputQueueOptionsAndFrames) {
  files::Diagnostics d;
  const auto doc = load(R"(graph: g
hosts: [m]
frames: { calibration: [rig.yaml], topics: tf }
components:
  a:
    type: t
    host: m
    inputs:
      x: { topic: p, depth: 3, drop: newest }
      y: { topic: q, drop: latest }
    outputs:
      z: { topic: r, drop: oldest }
)",
                        d);
  ASSERT_EQ(doc.components.size(), 1U);
  // The binding with a bad drop: is kept (the error is reported), with the default policy.
  ASSERT_EQ(doc.components[0].inputs.size(), 2U);
  EXPECT_TRUE(doc.components[0].inputs[0].drop_newest);
  EXPECT_FALSE(doc.components[0].inputs[1].drop_newest);
  EXPECT_EQ(doc.components[0].inputs[0].depth, 3);
  ASSERT_EQ(doc.calibration_files.size(), 1U);
  // Relative to the graph file's folder (text in memory: the working directory).
  EXPECT_EQ(std::filesystem::path(doc.calibration_files[0].value).filename(), "rig.yaml");
  EXPECT_TRUE(std::filesystem::path(doc.calibration_files[0].value).is_absolute());
  ASSERT_EQ(doc.transform_topics.size(), 1U);
  EXPECT_EQ(doc.transform_topics[0].value, "tf");
  const auto text = d.format();
  EXPECT_NE(text.find("test.yaml:10:28: error: components.a.inputs.y.drop: expected oldest or "
                      "newest (which message a full queue loses), got 'latest'"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("components.a.outputs.z.drop: unknown key"), std::string::npos) << text;
}

TEST(Loader, AnchorsAndAliasesShareSettings) {
  files::Diagnostics d;
  const auto doc = load(
      "graph: g\n"
      "hosts: [a]\n"
      "components:\n"
      "  t1: &tracker { type: tracker.people, host: a, params: { rate_hz: 10 } }\n"
      "  t2: *tracker\n",
      d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  ASSERT_EQ(doc.components.size(), 2U);
  EXPECT_EQ(doc.components[1].type.value, "tracker.people");
  EXPECT_EQ(doc.components[1].params[0].text, "10");
}

// A "billion laughs": each alias repeats the anchor before it ten times. yaml-cpp shares the
// nodes, but every reader walking the tree would meet 10^8 of them.
TEST(Loader, AliasesThatMultiplyAreRefusedAtTheAlias) {
  std::string text = "graph: g\nhosts: [a]\nl0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 8; ++level) {
    const std::string prev = "*l" + std::to_string(level - 1);
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  const auto errors = errors_of(text);
  EXPECT_EQ(errors,
            "test.yaml:7:45: error: alias *l3 (11111 nodes) expands the document past 100000 "
            "nodes\n  hint: aliases of aliases multiply; write the values out\n");
  // The same built inside one param's value.
  const auto param = errors_of(
      "graph: g\nhosts: [a]\ncomponents:\n  c:\n    type: t\n    host: a\n    params:\n"
      "      v0: &v0 [[1, 2, 3, 4, 5, 6, 7, 8, 9, 10], [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]]\n"
      "      v1: &v1 [*v0, *v0, *v0, *v0, *v0, *v0, *v0, *v0, *v0, *v0]\n"
      "      v2: &v2 [*v1, *v1, *v1, *v1, *v1, *v1, *v1, *v1, *v1, *v1]\n"
      "      v3: &v3 [*v2, *v2, *v2, *v2, *v2, *v2, *v2, *v2, *v2, *v2]\n"
      "      v4: [*v3, *v3, *v3, *v3, *v3, *v3, *v3, *v3, *v3, *v3]\n");
  EXPECT_NE(param.find("test.yaml:12:"), std::string::npos) << param;
  EXPECT_NE(param.find("expands the document past 100000 nodes"), std::string::npos) << param;
  // Nesting through aliases counts like nesting written out.
  std::string deep = "graph: g\nd0: &d0 " + std::string(20, '[') + std::string(20, ']') + "\n";
  deep += "d1: &d1 " + std::string(20, '[') + "*d0" + std::string(20, ']') + "\n";
  EXPECT_NE(errors_of(deep).find("test.yaml:3:29: error: alias *d0 nests 41 levels deep, more "
                                 "than the 32 a graph file may have"),
            std::string::npos)
      << errors_of(deep);
}

// YAML 1.2's core schema, as JSON Schema validators resolve plain scalars.
TEST(Loader, PlainScalarsAreTypedAsTheCoreSchemaTypesThem) {
  using files::ScalarKind;
  const std::vector<std::pair<std::string, ScalarKind>> cases = {
      {"", ScalarKind::kNull},          {"~", ScalarKind::kNull},
      {"Null", ScalarKind::kNull},      {"true", ScalarKind::kBool},
      {"FALSE", ScalarKind::kBool},     {"yes", ScalarKind::kString},
      {"7", ScalarKind::kInteger},      {"-7", ScalarKind::kInteger},
      {"+7", ScalarKind::kInteger},     {"0x1F", ScalarKind::kInteger},
      {"0o17", ScalarKind::kInteger},   {"0o8", ScalarKind::kString},
      {"0x", ScalarKind::kString},      {"7.5", ScalarKind::kFloat},
      {"7.", ScalarKind::kFloat},       {".5", ScalarKind::kFloat},
      {"1e3", ScalarKind::kFloat},      {"-2.5E-3", ScalarKind::kFloat},
      {"1e", ScalarKind::kString},      {"e3", ScalarKind::kString},
      {".", ScalarKind::kString},       {"-.inf", ScalarKind::kFloat},
      {".NaN", ScalarKind::kFloat},     {"-.nan", ScalarKind::kString},
      {"1.2.3", ScalarKind::kString},   {"7 7", ScalarKind::kString},
      {"kinect1", ScalarKind::kString},
  };
  for (const auto& [text, kind] : cases) {
    EXPECT_EQ(files::plain_scalar_kind(text), kind) << "'" << text << "'";
  }
}

TEST(Loader, TextThatYamlWouldDropIsAnErrorAtItsLine) {
  EXPECT_EQ(errors_of("graph: g\nhosts: [a]\n---\ngraph: h\n"),
            "test.yaml:3:1: error: a second YAML document ('---'): a graph file is one YAML "
            "document, the rest is ignored\n  hint: remove the '---' line, or put the second "
            "document in a file of its own\n");
  EXPECT_EQ(errors_of("graph: g\nhosts: [a]\n...\ncomponents: {}\n"),
            "test.yaml:4:1: error: text after the end-of-document marker '...' at line 3: a graph "
            "file is one YAML document, the rest is ignored\n  hint: remove the '...' line or "
            "what follows it\n");
  EXPECT_EQ(errors_of("  graph: g\nhosts: [a]\ncomponents: {}\n"),
            "test.yaml:1:3: error: the first line is indented 2 columns, so the document ends at "
            "line 2 (column 1) and everything from there on is ignored\n  hint: start the "
            "top-level keys at column 1\n");
  // An explicit start and end of the one document are fine.
  EXPECT_EQ(errors_of("---\ngraph: g\nhosts: [a]\n...\n"), "");
}

TEST(Loader, ReplicateSubstitutesTheIndexEverywhere) {
  files::Diagnostics d;
  const auto doc = load(
      "graph: g\n"
      "hosts: [c3, c4]\n"
      "replicate:\n"
      "  - count: 2\n"
      "    start: 3\n"
      "    components:\n"
      "      cam{i}:\n"
      "        type: sim.tof\n"
      "        host: c{i}\n"
      "        params: { seed: \"{i}\", scenario: \"s{i}.yaml\" }\n"
      "        outputs: { frame: \"tof{i}/frame\" }\n",
      d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  ASSERT_EQ(doc.components.size(), 2U);
  EXPECT_EQ(doc.components[1].name, "cam4");
  EXPECT_EQ(doc.components[1].host->value, "c4");
  EXPECT_EQ(doc.components[1].outputs[0].topic, "tof4/frame");
  EXPECT_EQ(doc.components[1].params[0].text, "4");
  EXPECT_EQ(doc.components[1].params[0].kind, files::ScalarKind::kInteger)
      << "quoted only for YAML's sake";
  EXPECT_EQ(doc.components[1].params[1].text, "s4.yaml");
  EXPECT_EQ(doc.components[1].replica, 4);
}

TEST(Loader, UnknownPlaceholderIsAnError) {
  EXPECT_NE(errors_of("graph: g\nhosts: [a]\nreplicate:\n  - count: 2\n    components:\n"
                      "      cam{j}: { type: sim.tof, host: a }\n")
                .find("unknown placeholder '{j}' in a replicate block"),
            std::string::npos);
}

class LoaderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ptg_loader_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(LoaderFiles, IncludeMergesAnOverlay) {
  write("rig.yaml", "hosts: [client1]\ncomponents:\n  cam: { type: sim.tof, host: client1 }\n");
  const auto top = write("top.yaml", "graph: g\nhosts: [master]\ninclude: rig.yaml\n");
  files::Diagnostics d;
  const auto doc = graph::load_graph_file(top, d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  EXPECT_EQ(doc.hosts.size(), 2U);
  ASSERT_EQ(doc.components.size(), 1U);
  EXPECT_EQ(doc.components[0].where.file, (dir_ / "rig.yaml").string());
  EXPECT_EQ(doc.files.size(), 2U);
}

TEST_F(LoaderFiles, MissingIncludeNamesTheIncludeLine) {
  const auto top = write("top.yaml", "graph: g\nhosts: [a]\ninclude: [gone.yaml]\n");
  files::Diagnostics d;
  graph::load_graph_file(top, d);
  EXPECT_NE(d.format().find("top.yaml:3:11: error: include: cannot open"), std::string::npos)
      << d.format();
}

TEST_F(LoaderFiles, BadInputGivesOneClearErrorEach) {
  struct Case {
    std::string name;
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"empty.yaml", "", "the file is empty"},
      {"scalar.yaml", "just a string\n", "expected a mapping"},
      {"latin1.yaml", "graph: caf\xe9\n", "1:11: error: not UTF-8: byte 0xe9"},
      {"overlong.yaml", "graph: \xc0\xaf\n", "not UTF-8: byte 0xc0"},
      {"tabs.yaml", "graph: g\n\thosts: [a]\n", "2:1: error: tab in indentation"},
      {"nested.yaml", std::string(100000, '['), "nested 33 levels deep, more than the 32"},
      {"deep_block.yaml",
       [] {
         std::string s;
         for (int i = 0; i < 200; ++i) s += std::string(static_cast<std::size_t>(i), ' ') + "a:\n";
         return s;
       }(),
       "nested 33 levels deep, more than the 32"},
      {"truncated.yaml", "graph: g\ncomponents: {a: {type: x", "not valid YAML"},
      {"dupkey.yaml", "graph: a\ngraph: b\nhosts: [x]\n", "2:1: error: graph: duplicate key"},
      {"nul.yaml", std::string("graph: g\0\n", 10), "not valid YAML"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    files::Diagnostics d;
    graph::load_graph_file(write(c.name, c.text), d);
    ASSERT_TRUE(d.has_errors());
    EXPECT_NE(d.format().find(c.expected), std::string::npos) << d.format();
    EXPECT_LE(d.errors(), 2U) << "one clear error, not a cascade:\n" << d.format();
  }
}

TEST_F(LoaderFiles, HugeFileIsRefusedUnread) {
  const auto big = write("big.yaml", "graph: g\n# " + std::string(10U << 20U, 'x') + "\n");
  files::Diagnostics d;
  graph::load_graph_file(big, d);
  EXPECT_NE(d.format().find("graph file is longer than 1 MiB"), std::string::npos) << d.format();
}

// /dev/zero has no size and no end: the read stops one byte past the limit.
TEST_F(LoaderFiles, EveryReadIsBoundedWhateverTheFileIs) {
  files::Diagnostics d;
  graph::load_graph_file("/dev/zero", d);
  EXPECT_EQ(d.format(),
            "/dev/zero: error: graph file is longer than 1 MiB: stopped reading there; is this the "
            "right file?\n");
}

TEST_F(LoaderFiles, DirectoryAndMissingFile) {
  files::Diagnostics d;
  graph::load_graph_file(dir_, d);
  graph::load_graph_file(dir_ / "nothing.yaml", d);
  const auto text = d.format();
  EXPECT_NE(text.find("is a directory, expected a graph file"), std::string::npos) << text;
  EXPECT_NE(text.find("nothing.yaml': no such file"), std::string::npos) << text;
}

TEST(Diagnostics, ClosestNameIsAPlausibleTypo) {
  const std::vector<std::string> names = {"tracker.people", "counter.flow", "sim.rgbd"};
  EXPECT_EQ(files::closest("tracker.peopel", names), "tracker.people");
  EXPECT_EQ(files::closest("sim.rgb", names), "sim.rgbd");
  EXPECT_EQ(files::closest("camera", names), "");
  EXPECT_EQ(files::suggestion("xyz", {"a", "b"}), "expected one of: a, b");
}

}  // namespace
}  // namespace ptg
