// sink.record and source.replay on the deterministic harness: what is recorded is what was sent
// (read back with our reader and, where Node.js is installed, decoded by Foxglove's own MCAP, IDL
// and CDR libraries); what is played arrives complete, in order, restamped to the playback; a cut
// recording plays up to its last complete chunk; an existing recording is never overwritten.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>

#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "graph/check.hpp"
#include "idl/fastdds/system.h"
#include "idl/msgs/serialize.hpp"
#include "tests/support/simulate.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

class RecordReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_record_replay_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  graph::CheckedGraph load(const std::string& components) {
    const auto file = dir_ / "graph.yaml";
    std::ofstream(file) << "graph: record_test\ndds: { domain: " << 100 + getpid() % 50
                        << " }\nhosts: [h]\ncomponents:\n"
                        << components;
    auto checked = graph::check_graph_file(file, component::builtin_registry());
    EXPECT_FALSE(checked.diagnostics.has_errors()) << checked.diagnostics.format();
    return checked;
  }

  // `limit` of graph time, or until `done` holds of the log.
  std::string run(const graph::CheckedGraph& g, std::chrono::milliseconds limit,
                  const std::function<bool(const std::string& log)>& done = {}) {
    if (!done) return testing::simulate(g.graph, limit);
    return testing::simulate(g.graph, limit, {}, {},
                             [&](const harness::GraphHarness& h) { return done(h.log()); });
  }

  fs::path record_probes(int count, int chunk_kib = 1024) {
    const auto file = dir_ / "probes.mcap";
    const auto g =
        load("  src: { type: util.probe_source, host: h, params: { rate_hz: 400, count: " +
             std::to_string(count) +
             ", payload_bytes: 3000 }, outputs: { probes: probes/raw } }\n"
             "  rec: { type: sink.record, host: h, params: { file: " +
             file.string() + ", chunk_kib: " + std::to_string(chunk_kib) +
             " }, inputs: { probe: { topic: probes/raw, depth: 2000 } } }\n");
    // Until the source has sent them all (at 400 Hz).
    const auto sent_all = "sent all " + std::to_string(count) + " probes";
    const auto log = run(g, std::chrono::milliseconds(15000), [&](const std::string& so_far) {
      return so_far.find(sent_all) != std::string::npos;
    });
    EXPECT_NE(log.find("recorded " + std::to_string(count) + " messages on 1 topics"),
              std::string::npos)
        << log;
    return file;
  }

  std::string play(const fs::path& file, const std::string& params = "") {
    const auto report = dir_ / "report.yaml";
    const auto g =
        load("  player: { type: source.replay, host: h, params: { file: " + file.string() + params +
             " }, outputs: { probe: probes/raw } }\n"
             "  sink: { type: util.probe_sink, host: h, params: { report: " +
             report.string() +
             // Deep: the player sends a burst per tick, and the count must be exact.
             " }, inputs: { probes: { topic: probes/raw, depth: 2000 } } }\n");
    const auto log = run(g, std::chrono::milliseconds(2500));
    std::ifstream in(report);
    std::stringstream text;
    text << in.rdbuf();
    return log + "\n" + text.str();
  }

  fs::path dir_;
};

TEST_F(RecordReplay, RecordsWhatWasSentAsCdrWithTheCatalogSchema) {
  const auto file = record_probes(120);
  const auto contents = record::McapReader().read_all(file);
  ASSERT_EQ(contents.channels.size(), 1U);
  const auto& channel = contents.channels.front();
  EXPECT_EQ(channel.topic, "probes/raw");
  EXPECT_EQ(channel.message_encoding, "cdr");
  ASSERT_EQ(contents.schemas.size(), 1U);
  const auto& schema = contents.schemas.front();
  EXPECT_EQ(schema.id, channel.schema_id);
  EXPECT_EQ(schema.name, "ptg::msg::Probe");
  EXPECT_EQ(schema.encoding, "omgidl");
  const std::string idl(reinterpret_cast<const char*>(schema.data.data()), schema.data.size());
  EXPECT_NE(idl.find("struct Probe {"), std::string::npos);
  EXPECT_NE(idl.find("struct MessageHeader {"), std::string::npos);
  EXPECT_EQ(idl.find("#include"), std::string::npos) << "viewers do not resolve includes";
  ASSERT_EQ(contents.messages.size(), 120U);
  for (std::size_t i = 0; i < contents.messages.size(); ++i) {
    msg::Probe p;
    msgs::deserialize(contents.messages[i].payload, p);
    EXPECT_EQ(p.index(), i);
    EXPECT_EQ(p.payload().size(), 3000U);
    EXPECT_EQ(static_cast<std::int64_t>(contents.messages[i].publish_time_ns),
              p.header().stamp_ns());
    EXPECT_GE(contents.messages[i].log_time_ns, contents.messages[i].publish_time_ns);
  }
}

TEST_F(RecordReplay, ForeignReadersDecodeTheRecording) {
  const auto modules = fs::path(PTG_SOURCE_DIR) / "build/npm/node_modules";
  if (access("/usr/bin/node", X_OK) != 0) GTEST_SKIP() << "Node.js is not installed";
  if (!fs::exists(modules / "@foxglove/omgidl-serialization") ||
      !fs::exists(modules / "@mcap/core")) {
    GTEST_SKIP()
        << "@mcap/core and @foxglove/omgidl-* are not in build/npm (tools/test installs them)";
  }
  const auto file = record_probes(50, 16);
  auto node = [&](const std::string& script) {
    const std::string command = "MCAP_NODE_MODULES=" + modules.string() + " node " +
                                (fs::path(PTG_SOURCE_DIR) / "tests/tools" / script).string() + " " +
                                file.string() + " 2>&1";
    std::string out;
    const std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    std::array<char, 4096> buffer{};
    while (fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) out += buffer.data();
    return out;
  };
  const auto summary = node("mcap_read.mjs");
  EXPECT_NE(summary.find("\"messageCount\": 50"), std::string::npos) << summary;
  const auto decoded = node("mcap_decode.mjs");
  EXPECT_NE(decoded.find("\"topic\":\"probes/raw\",\"schema\":\"ptg::msg::Probe\",\"count\":50"),
            std::string::npos)
      << decoded;
  EXPECT_NE(decoded.find("\"index\":\"0\""), std::string::npos) << decoded;
  EXPECT_NE(decoded.find("\"source\":\"src\""), std::string::npos) << decoded;
}

TEST_F(RecordReplay, PlaysEveryMessageInOrderRestampedToThePlayback) {
  const auto file = record_probes(200);
  const auto result = play(file, ", speed: 4");
  EXPECT_NE(result.find("played 200 messages"), std::string::npos) << result;
  EXPECT_NE(result.find("received: 200"), std::string::npos) << result;
  EXPECT_NE(result.find("complete_in_order: true"), std::string::npos) << result;
  // Restamped to now: the sink's latency (receive - stamp) is small and never negative at 4x.
  const auto p50 = result.find("latency_p50_ms: ");
  ASSERT_NE(p50, std::string::npos) << result;
  const double latency = std::stod(result.substr(p50 + 16));
  EXPECT_GE(latency, -1.0) << result;
  EXPECT_LT(latency, 100.0) << result;
}

TEST_F(RecordReplay, ACutRecordingPlaysUpToItsLastCompleteChunk) {
  const auto file = record_probes(300, 64);  // 64 KiB chunks of about 20 probes
  const auto complete = record::McapReader().read_all(file).messages.size();
  ASSERT_EQ(complete, 300U);
  fs::resize_file(file, fs::file_size(file) * 2 / 3);
  const auto cut = record::McapReader().read_all(file);
  ASSERT_TRUE(cut.truncated_at.has_value());
  const auto kept = cut.messages.size();
  EXPECT_GT(kept, 100U);
  EXPECT_LT(kept, 300U);
  const auto result = play(file, ", speed: 4");
  EXPECT_NE(result.find("played " + std::to_string(kept) + " messages; the recording is cut"),
            std::string::npos)
      << result;
  EXPECT_NE(result.find("received: " + std::to_string(kept)), std::string::npos) << result;
  EXPECT_NE(result.find("complete_in_order: true"), std::string::npos) << result;
}

TEST_F(RecordReplay, AnExistingRecordingIsNeverOverwritten) {
  const auto file = record_probes(20);
  const auto size = fs::file_size(file);
  const auto g = load(
      "  src: { type: util.probe_source, host: h, params: { rate_hz: 100 }, outputs: { probes: p } "
      "}\n"
      "  rec: { type: sink.record, host: h, params: { file: " +
      file.string() + " }, inputs: { probe: p } }\n");
  const auto log = run(g, std::chrono::milliseconds(500));
  EXPECT_NE(log.find("exists: refusing to overwrite it (set overwrite: true)"), std::string::npos)
      << log;
  EXPECT_EQ(fs::file_size(file), size);
  EXPECT_EQ(record::McapReader().read_all(file).messages.size(), 20U);
}

// Numbered, as a deployed rig's recorder restarted by its supervisor: each start keeps what is
// there and writes the first free FILE.N.mcap, and overwrite with numbered is refused.
TEST_F(RecordReplay, ANumberedRecorderKeepsEachStartsFile) {
  const auto file = record_probes(20);
  const auto graph_with = [&](const std::string& params) {
    return load(
        "  src: { type: util.probe_source, host: h, params: { rate_hz: 100, count: 10 }, "
        "outputs: { probes: p } }\n"
        "  rec: { type: sink.record, host: h, params: { file: " +
        file.string() + params + " }, inputs: { probe: p } }\n");
  };
  const auto sent_all = [](const std::string& so_far) {
    return so_far.find("sent all 10 probes") != std::string::npos;
  };
  const auto numbered = graph_with(", numbered: true");
  for (int start = 1; start <= 2; ++start) {
    const auto log = run(numbered, std::chrono::milliseconds(2000), sent_all);
    auto written = file;
    written.replace_filename(file.stem().string() + "." + std::to_string(start) + ".mcap");
    EXPECT_NE(log.find("recorded 10 messages on 1 topics to " + written.string()),
              std::string::npos)
        << log;
    EXPECT_EQ(record::McapReader().read_all(written).messages.size(), 10U);
  }
  EXPECT_EQ(record::McapReader().read_all(file).messages.size(), 20U);
  const auto both =
      run(graph_with(", numbered: true, overwrite: true"), std::chrono::milliseconds(500));
  EXPECT_NE(both.find("overwrite and numbered exclude each other"), std::string::npos) << both;
  EXPECT_EQ(record::McapReader().read_all(file).messages.size(), 20U);
}

// Two recorders given one file (overwrite: true, as the demo sets): the first records, the
// second refuses with the path and the holder, and what the first wrote stays whole.
TEST_F(RecordReplay, TwoRecordersNeverShareAFile) {
  const auto file = dir_ / "shared.mcap";
  const auto g = load(
      "  src: { type: util.probe_source, host: h, params: { rate_hz: 100, count: 30 }, "
      "outputs: { probes: p } }\n"
      "  rec_a: { type: sink.record, host: h, params: { file: " +
      file.string() +
      ", overwrite: true }, inputs: { probe: p } }\n"
      "  rec_b: { type: sink.record, host: h, params: { file: " +
      file.string() + ", overwrite: true }, inputs: { probe: p } }\n");
  const auto log = run(g, std::chrono::milliseconds(2000), [](const std::string& so_far) {
    return so_far.find("sent all 30 probes") != std::string::npos;
  });
  EXPECT_NE(log.find(file.string() + " is being written by another recorder (pid " +
                     std::to_string(getpid()) + ", this process"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("recorded 30 messages on 1 topics to " + file.string()), std::string::npos)
      << log;
  EXPECT_EQ(record::McapReader().read_all(file).messages.size(), 30U);
}

}  // namespace
}  // namespace ptg
