// tof.propagator inside the runtime: sim.tof (tof_lab's tof_0) and sim.truth's human clouds 1 s
// late give segmentations that agree with sim.tof's truth masks of the same frames, with the
// ground truth's age in every message; without the camera's calibration every frame is refused
// by name; ground truth from the future (a clock 5 s ahead) is counted and reported.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "components/api/registry.hpp"
#include "components/eval/core/mask_metrics.hpp"
#include "components/record/core/mcap.hpp"
#include "graph/check.hpp"
#include "idl/fastdds/perception.h"
#include "idl/msgs/header.hpp"
#include "idl/msgs/serialize.hpp"
#include "tests/support/simulate.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg {
namespace {

namespace fs = std::filesystem;

std::string source(const std::string& relative) {
  return (fs::path(PTG_SOURCE_DIR) / relative).string();
}

class PropagatorInTheRuntime : public ::testing::Test {
 protected:
  // `truth_params`, `propagator_params`: params of sim.truth and tof.propagator; `calibrated`:
  // the graph names tof_lab's rig.
  std::string run(const std::string& name, bool calibrated, const std::string& truth_params,
                  const std::string& propagator_params = "") {
    const auto file = dir_.file(name + ".yaml");
    std::ofstream(file)
        << "graph: " << name << "\ndds: { domain: " << 190 + getpid() % 40 << " }\nhosts: [h]\n"
        << (calibrated
                ? "frames: { calibration: " + source("configs/calibration/tof_lab.yaml") + " }\n"
                : "")
        << "components:\n"
        << "  tof: { type: sim.tof, host: h, params: { scenario: "
        << source("configs/scenarios/tof_lab.yaml")
        << ", camera: tof_0 }, outputs: { frame: f, truth_mask: m } }\n"
        << "  truth: { type: sim.truth, host: h, params: { scenario: "
        << source("configs/scenarios/tof_lab.yaml") << ", " << truth_params
        << " }, outputs: { human_clouds: late } }\n"
        << "  propagator: { type: tof.propagator, host: h, params: { " << propagator_params
        << " }, inputs: { frame: f, ground_truth: late }, outputs: { segmentation: s } }\n"
        << "  rec_s: { type: sink.record, host: h, params: { file: "
        << dir_.file(name + "_s.mcap").string()
        << " }, inputs: { human_segmentation: { topic: s, depth: 2000 } } }\n"
        << "  rec_m: { type: sink.record, host: h, params: { file: "
        << dir_.file(name + "_m.mcap").string()
        << " }, inputs: { human_segmentation: { topic: m, depth: 2000 } } }\n";
    return testing::check_and_simulate(file, std::chrono::milliseconds(4000));
  }

  std::map<std::int64_t, msg::HumanSegmentation> read(const std::string& file) const {
    std::map<std::int64_t, msg::HumanSegmentation> out;
    if (!fs::exists(dir_.file(file))) return out;
    for (const auto& m : record::McapReader().read_all(dir_.file(file)).messages) {
      msg::HumanSegmentation s;
      msgs::deserialize(m.payload, s);
      out[s.header().stamp_ns()] = std::move(s);
    }
    return out;
  }

  testing::TempDir dir_{"ptg_tof_propagator_"};
};

TEST_F(PropagatorInTheRuntime, SegmentsEveryFrameFromGroundTruthOneSecondLate) {
  const auto log = run("late", true, "delay_s: 1");
  const auto estimated = read("late_s.mcap");
  const auto truth = read("late_m.mcap");
  ASSERT_GT(estimated.size(), 60U) << log;  // 4 s at 40 fps, most of them
  eval::MaskScorer scorer;
  std::size_t tracked = 0;
  for (const auto& [stamp, s] : estimated) {
    EXPECT_EQ(msgs::frame_id(s), "tof_0_optical");
    ASSERT_EQ(s.mask().size(), static_cast<std::size_t>(s.width()) * s.height());
    if (s.ground_truth_stamp_ns() == 0) continue;  // nothing to rest on yet
    ++tracked;
    // The ground truth is a second old, give or take a frame and the thinning to 5 Hz.
    EXPECT_GT(s.ground_truth_age_ns(), 900'000'000) << stamp;
    EXPECT_LT(s.ground_truth_age_ns(), 1'300'000'000) << stamp;
    const auto t = truth.find(stamp);
    ASSERT_NE(t, truth.end()) << "no truth mask at " << stamp;
    scorer.add(stamp, {s.width(), s.height(), s.mask()},
               {t->second.width(), t->second.height(), t->second.mask()});
    std::size_t selected = 0;
    for (const auto m : s.mask()) selected += m != 0 ? 1U : 0U;
    EXPECT_EQ(s.selected().x().size(), selected);
  }
  ASSERT_GT(tracked, 30U) << log;
  const auto& total = scorer.metrics().total;
  EXPECT_GE(total.precision(), 0.9) << log;
  EXPECT_GE(total.recall(), 0.85) << log;
  EXPECT_NE(log.find("ground truths applied"), std::string::npos) << log;
  // Latency, acquisition to segmentation at the recorder (a figure, not a goal: tests never
  // assert time): the graph clock when the recorder got each message minus its stamp.
  std::vector<std::int64_t> latency;
  for (const auto& m : record::McapReader().read_all(dir_.file("late_s.mcap")).messages) {
    msg::HumanSegmentation seg;
    msgs::deserialize(m.payload, seg);
    latency.push_back(static_cast<std::int64_t>(m.log_time_ns) - seg.header().stamp_ns());
  }
  std::sort(latency.begin(), latency.end());
  std::printf(
      "%zu frames with ground truth: precision %.3f recall %.3f; latency from "
      "acquisition to the recorder: median %.1f ms (ground truth: 1000 ms)\n",
      tracked, total.precision(), total.recall(),
      static_cast<double>(latency[latency.size() / 2]) / 1e6);
}

TEST_F(PropagatorInTheRuntime, WithoutCalibrationEveryFrameIsRefusedByName) {
  const auto log = run("uncalibrated", false, "delay_s: 1");
  EXPECT_NE(log.find("ToF frame refused: no pose for its camera 'tof_0_optical'"),
            std::string::npos)
      << log;
  EXPECT_TRUE(read("uncalibrated_s.mcap").empty());
}

// Ground truth of "now" at 200 Hz against 40 fps frames: most of it is newer than the newest
// frame, and with a match tolerance of 1 ms the propagator takes it for a clock ahead of the
// camera's: counted and reported, never applied to a wrong frame.
TEST_F(PropagatorInTheRuntime, GroundTruthNewerThanEveryFrameIsReported) {
  const auto log = run("skew", true, "delay_s: 0, rate_hz: 200", "match_tolerance_s: 0.001");
  EXPECT_NE(log.find("newer than the newest ToF frame: the clocks disagree"), std::string::npos)
      << log;
  EXPECT_NE(log.find(" from the future"), std::string::npos) << log;
}

}  // namespace
}  // namespace ptg
