// The tracker and the flow counter end to end, as a user runs them: their accuracy scenes
// through `ptgraph run` on the simulated clock, scored by `pteval` against their goals;
// and the flow counter killed mid-run, then restarted, without losing a counted event.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "components/record/core/mcap.hpp"
#include "idl/fastdds/perception.h"
#include "idl/msgs/serialize.hpp"
#include "tests/support/files.hpp"
#include "tests/support/run_program.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

class Accuracy : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::current_path(PTG_SOURCE_DIR);
    dir_ = fs::temp_directory_path() / ("ptg_accuracy_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A shipped graph with its report/ files moved into this test's folder.
  fs::path graph_copy(const std::string& name) {
    std::string text = testing::read_text(fs::path("configs/graphs") / (name + ".yaml"));
    text = std::regex_replace(text, std::regex("report/"), (dir_ / "").string());
    // Calibration files are named relative to the graph's own folder.
    text = std::regex_replace(text, std::regex(R"(\.\./calibration/)"),
                              (fs::absolute("configs/calibration") / "").string());
    auto file = dir_ / (name + ".yaml");
    std::ofstream(file) << text;
    return file;
  }

  static testing::ProgramRun ptgraph(std::vector<std::string> args) {
    return testing::run_program(PTG_PTGRAPH, std::move(args), std::chrono::seconds(200));
  }
  static testing::ProgramRun pteval(std::vector<std::string> args) {
    return testing::run_program(PTG_PTEVAL, std::move(args), std::chrono::seconds(60));
  }

  fs::path dir_;
};

TEST_F(Accuracy, OperatingRoomTrackedWithTheRealDetectors) {
  // The four corner Kinect v2 clouds through the real detector.ground_based instead of
  // sim.detections, into the tracker; MOTA at least 0.9 within 1 m.
  const auto run = ptgraph({"run", graph_copy("or_detectors").string(), "--local", "--clock", "sim",
                            "--speed", "0.5", "--duration", "32", "--no-table"});
  ASSERT_EQ(run.status, 0) << run.output;
  const auto rec = (dir_ / "or_detectors.mcap").string();
  const auto scored = pteval({"tracks", rec, "--min-mota", "0.9"});
  EXPECT_EQ(scored.status, 0) << scored.output;
  const auto detections = pteval({"detections", rec, "--threshold", "0.3"});
  EXPECT_EQ(detections.status, 0) << detections.output;
  const std::regex scores(
      R"(all cameras: [^\n]*\n  precision +([0-9.]+)[^\n]*\n  recall +([0-9.]+))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(detections.output, m, scores)) << detections.output;
  EXPECT_GE(std::stod(m[1]), 0.95) << detections.output;  // precision
  EXPECT_GE(std::stod(m[2]), 0.85) << detections.output;  // recall
}

TEST_F(Accuracy, OperatingRoomTracksMeetTheGoals) {
  // Five people, four cameras, 120 s of scenario time; 10% missed and ~5% false detections.
  const auto run = ptgraph({"run", graph_copy("or_tracking").string(), "--local", "--clock", "sim",
                            "--speed", "4", "--duration", "32", "--no-table"});
  ASSERT_EQ(run.status, 0) << run.output;
  const auto rec = (dir_ / "or_tracking.mcap").string();
  const auto scored = pteval({"tracks", rec, "--min-mota", "0.95", "--min-idf1", "0.9", "--json",
                              (dir_ / "or.json").string(), "--svg", (dir_ / "or.svg").string()});
  EXPECT_EQ(scored.status, 0) << scored.output;
  EXPECT_NE(scored.output.find("CLEAR MOT, match within 1 m"), std::string::npos);
  EXPECT_NE(scored.output.find("CLEAR MOT, match within 0.5 m"), std::string::npos);
  EXPECT_NE(testing::read_text(dir_ / "or.json").find("\"metric\""), std::string::npos);
  EXPECT_NE(testing::read_text(dir_ / "or.svg").find("<polyline"), std::string::npos);
  // A goal nobody can meet fails with its own exit status.
  EXPECT_EQ(pteval({"tracks", rec, "--min-mota", "1.01"}).status, 4);
  // Every tentative track counted too: more false positives, a lower MOTA than the default.
  const auto all = pteval({"tracks", rec, "--states", "all", "--threshold", "1"});
  EXPECT_EQ(all.status, 0) << all.output;
  // A sweep of one parameter (here the same recording twice) draws every metric against it.
  const auto sweep =
      pteval({"sweep", "speed", "1=" + rec, "2=" + rec, "-o", (dir_ / "sweep.svg").string()});
  EXPECT_EQ(sweep.status, 0) << sweep.output;
  EXPECT_NE(testing::read_text(dir_ / "sweep.svg").find("MOTA"), std::string::npos);
  // The detections themselves: ~5% of them false, 10% of the people a camera sees missed.
  const auto detections = pteval({"detections", rec, "--threshold", "0.3"});
  EXPECT_EQ(detections.status, 0) << detections.output;
  const std::regex precision(R"(all cameras: [^\n]*\n  precision +([0-9.]+))");
  std::smatch p;
  ASSERT_TRUE(std::regex_search(detections.output, p, precision)) << detections.output;
  EXPECT_NEAR(std::stod(p[1]), 0.95, 0.02);
  // The EM estimate finds the simulated 5 cm detection noise.
  const auto em = pteval({"em", rec, "--iterations", "30"});
  EXPECT_EQ(em.status, 0) << em.output;
  const std::regex sigma(R"(sigma (0\.0[0-9]+) m, (0\.0[0-9]+) m)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(em.output, m, sigma)) << em.output;
  EXPECT_NEAR(std::stod(m[1]), 0.05, 0.01);
  EXPECT_NEAR(std::stod(m[2]), 0.05, 0.01);
}

TEST_F(Accuracy, DoorwayFlowCountMeetsTheGoal) {
  // About 200 crossings in 520 s, pairs side by side and U-turns included.
  const auto run = ptgraph({"run", graph_copy("doorway_flow").string(), "--local", "--clock", "sim",
                            "--speed", "8", "--duration", "66", "--no-table"});
  ASSERT_EQ(run.status, 0) << run.output;
  const auto scored = pteval({"flow", (dir_ / "doorway_flow.mcap").string(), "--zones",
                              "configs/zones/doorway.yaml", "--min-accuracy", "0.98"});
  EXPECT_EQ(scored.status, 0) << scored.output;
  const std::regex crossings(R"((\d+) real crossings)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(scored.output, m, crossings)) << scored.output;
  EXPECT_GE(std::stoi(m[1]), 190);
}

std::vector<std::string> event_lines(const fs::path& log) {
  std::vector<std::string> lines;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v1 ", 0) == 0) lines.push_back(line);
  }
  return lines;
}

TEST_F(Accuracy, AKilledCounterLosesNoCountedEvent) {
  const auto graph = graph_copy("doorway_flow").string();
  const auto log = dir_ / "doorway_flow.events";
  {
    graph::ChildProcess run(
        {.executable = PTG_PTGRAPH,
         .args = {"run", graph, "--host", "door", "--clock", "sim", "--speed", "8", "--no-table"},
         .output = dir_ / "first.log"});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (event_lines(log).size() < 4 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_EQ(::kill(run.pid(), SIGKILL), 0);  // a power cut, as far as the process can tell
    EXPECT_EQ(run.wait_for(std::chrono::seconds(10)), 128 + SIGKILL);
  }
  const auto before = event_lines(log);
  ASSERT_GE(before.size(), 4U) << testing::read_text(dir_ / "first.log");
  std::size_t a_to_b = 0;
  for (const auto& l : before) a_to_b += l.find(" A_TO_B ") != std::string::npos ? 1 : 0;
  const auto again = ptgraph({"run", graph, "--host", "door", "--clock", "sim", "--speed", "8",
                              "--duration", "3", "--no-table"});
  ASSERT_EQ(again.status, 0) << again.output;
  const std::string restored = std::to_string(before.size()) + " events restored (" +
                               std::to_string(a_to_b) + " A->B, " +
                               std::to_string(before.size() - a_to_b) + " B->A)";
  EXPECT_NE(again.output.find(restored), std::string::npos) << restored << "\n" << again.output;
  // The restarted counter's totals start from what was counted before the kill.
  record::McapCursor cursor((dir_ / "doorway_flow.mcap").string());
  std::optional<msg::FlowCount> first;
  while (const auto message = cursor.next()) {
    const auto& channel = cursor.channels().at(message->channel_id);
    if (cursor.schemas().at(channel.schema_id).name != "ptg::msg::FlowCount") continue;
    first.emplace();
    msgs::deserialize(message->payload, *first);
    break;
  }
  ASSERT_TRUE(first.has_value());
  EXPECT_GE(first->a_to_b() + first->b_to_a(), before.size());
  EXPECT_GE(first->a_to_b(), a_to_b);
  const auto after = event_lines(log);
  ASSERT_GE(after.size(), before.size());
  EXPECT_TRUE(std::equal(before.begin(), before.end(), after.begin()));
}

}  // namespace
}  // namespace ptg
