// tracker.people, counter.flow and eval.tracks on the deterministic harness: tracks at the
// tracker's own rate whatever the number of cameras, detections in a frame nobody knows refused
// and counted, a counter that refuses a bad zones file by line, and the live scores in the log.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "components/api/registry.hpp"
#include "components/record/core/mcap.hpp"
#include "graph/check.hpp"
#include "tests/support/files.hpp"
#include "tests/support/simulate.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

class TrackerCounter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ptg_tracker_counter_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Three cameras of the OR scenario's detections at 30 Hz each, into the tracker.
  std::string graph_text(const std::string& tracker_params, const std::string& extra) const {
    const auto scenario = (fs::path(PTG_SOURCE_DIR) / "configs/scenarios/or.yaml").string();
    std::string g = "graph: tracker_test\ndds: { domain: " + std::to_string(60 + getpid() % 40) +
                    " }\nhosts: [h]\ncomponents:\n  truth: { type: sim.truth, host: h, params: "
                    "{ scenario: " +
                    scenario + " }, outputs: { truth: truth } }\n";
    for (int i = 1; i <= 3; ++i) {
      g += "  cam" + std::to_string(i) +
           ": { type: sim.detections, host: h, params: { scenario: " + scenario +
           ", camera: kinect" + std::to_string(i) + ", seed: " + std::to_string(i) +
           " }, inputs: { truth: truth }, outputs: { detections: detections } }\n";
    }
    g += "  tracker: { type: tracker.people, host: h, params: { " + tracker_params +
         " }, inputs: { detections: detections }, outputs: { tracks: tracks } }\n" + extra;
    return g;
  }

  // `graph_time` of the graph on the harness's manual clock.
  std::string run(const std::string& text, std::chrono::milliseconds graph_time) const {
    const auto file = dir_ / "graph.yaml";
    std::ofstream(file) << text;
    return testing::check_and_simulate(file, graph_time);
  }

  fs::path dir_;
};

TEST_F(TrackerCounter, TracksComeAtTheTrackersRateWhateverTheNumberOfCameras) {
  const auto recording = dir_ / "run.mcap";
  const auto log =
      run(graph_text("rate_hz: 10",
                     "  rec: { type: sink.record, host: h, params: { file: " + recording.string() +
                         " }, inputs: { tracks: tracks, detections: detections } }\n"
                         "  scores: { type: eval.tracks, host: h, params: { "
                         "log_every_s: 1 }, inputs: { truth: truth, tracks: "
                         "tracks } }\n"),
          std::chrono::milliseconds(3000));
  const auto contents = record::McapReader().read_all(recording);
  std::map<std::uint16_t, std::string> topic;
  for (const auto& c : contents.channels) topic[c.id] = c.topic;
  std::size_t tracks = 0, detections = 0;
  for (const auto& m : contents.messages) {
    tracks += topic[m.channel_id] == "tracks" ? 1 : 0;
    detections += topic[m.channel_id] == "detections" ? 1 : 0;
  }
  // 3 s of graph time: a tracks message every 0.1 s and the rest at stop, for three cameras'
  // detections at 30 Hz each.
  EXPECT_EQ(tracks, 31U) << log;
  EXPECT_EQ(detections, 3U * 90U) << log;
  EXPECT_NE(log.find("scores: "), std::string::npos) << log;
  EXPECT_NE(log.find("MOTA "), std::string::npos) << log;
}

TEST_F(TrackerCounter, DetectionsInAnUnknownFrameAreRefusedAndCounted) {
  // The detections are in `world`; a tracker asked for `map` has no transform to it.
  const auto log = run(graph_text("frame: map", ""), std::chrono::milliseconds(1500));
  EXPECT_NE(log.find("dropped: unknown frame"), std::string::npos) << log;
  const std::regex counted(
      R"(refused: \d+ late, \d+ from the future, \d+ duplicate, (\d+) in an unknown frame)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, counted)) << log;
  EXPECT_GT(std::stoi(m[1]), 10);
  EXPECT_NE(log.find("0 tracks started"), std::string::npos) << log;
}

TEST_F(TrackerCounter, ACounterWithABadZonesFileDoesNotStartAndSaysWhere) {
  const auto zones = dir_ / "zones.yaml";
  std::ofstream(zones)
      << "a: [[0, 0], [1, 0], [1, 1], [0, 1]]\nb: [[0.5, 0.5], [2, 0.5], [2, 2]]\n";
  const auto log =
      run(graph_text("", "  counter: { type: counter.flow, host: h, params: { zones: " +
                             zones.string() + ", event_log: " + (dir_ / "events.log").string() +
                             " }, inputs: { tracks: tracks } }\n"),
          std::chrono::milliseconds(1000));
  EXPECT_NE(log.find(zones.string() + ":2:"), std::string::npos) << log;
  EXPECT_NE(log.find("counter"), std::string::npos) << log;
}

}  // namespace
}  // namespace ptg
