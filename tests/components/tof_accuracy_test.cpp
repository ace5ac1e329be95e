// The ToF propagator (seed 000) on the simulator: the offline replay (tools/pteval/tof_replay),
// scored per pixel against the person labels of each frame. The goal at 1 s delay on the
// evaluation scene, beside the Kinect and on the narrow pmd_s3 with two people; 5 s late with and
// without the refinement inside the propagation; two people keep their ids; ToF cameras opposite
// and 135 degrees from the Kinect with only the Kinect's view as ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "components/sim/scenario_file.hpp"
#include "tools/pteval/tof_replay.hpp"

namespace ptg::tof {
namespace {

namespace fs = std::filesystem;

sim::Scenario scenario(const std::string& name) {
  return sim::load_scenario_or_throw(fs::path(PTG_SOURCE_DIR) / "configs/scenarios" / name);
}

// The paper's subset 2 (its A2): frames where tracking was performed (some pixel found).
eval::PixelCounts tracked(const ReplayResult& r) {
  eval::PixelCounts c;
  for (const auto& f : r.frames) {
    if (f.counts.tp == 0) continue;
    c.tp += f.counts.tp;
    c.fp += f.counts.fp;
    c.fn += f.counts.fn;
  }
  return c;
}

// The goal on subset 2 (frames after the first ground truth applied): precision and recall 0.95.
void expect_goal(const ReplayResult& r) {
  EXPECT_GE(r.after_first_truth.precision(), 0.95);
  EXPECT_GE(r.after_first_truth.recall(), 0.95);
}

TEST(ToFPropagatorOnTheSimulator, MeetsTheGoalAtOneSecondBesideTheKinect) {
  ReplayOptions o;
  o.camera = "tof_0";
  o.delay_s = 1;
  const auto r = replay(scenario("tof_lab.yaml"), o);
  ASSERT_GT(r.frames.size(), 2000U);  // 60 s at 40 fps
  expect_goal(r);
  // Before the first ground truth arrives nothing can be found: subset 1 pays for that second.
  EXPECT_LT(r.all.recall(), r.after_first_truth.recall());
  EXPECT_GT(r.stats.ground_truth_applied, 250U);  // 5 a second (max_ground_truth_hz) over 59 s
  EXPECT_GT(r.stats.ground_truth_thinned, 1000U);
  EXPECT_EQ(r.stats.ground_truth_too_old + r.stats.ground_truth_future, 0U);
}

// 5 s late: 200 frames between the ground truth and the newest frame. Refined every 0.1 s on the
// way (refine_interval_s), the map stays on the person; splatted only, as seed 000 does, it
// drifts off (subset 2 recall 0.913 against 0.987 on the whole scene).
TEST(ToFPropagatorOnTheSimulator, FiveSecondsLateStaysOnThePerson) {
  ReplayOptions o;
  o.camera = "tof_0";
  o.delay_s = 5;
  o.duration_s = 35;
  const auto refined = replay(scenario("tof_lab.yaml"), o);
  o.propagator.refine_interval_s = 0;
  const auto splatted = replay(scenario("tof_lab.yaml"), o);
  expect_goal(refined);
  EXPECT_GT(refined.after_first_truth.recall(), splatted.after_first_truth.recall());
  EXPECT_GT(refined.stats.propagated_refinements, 1000U);
  EXPECT_EQ(splatted.stats.propagated_refinements, 0U);
}

TEST(ToFPropagatorOnTheSimulator, TwoPeopleKeepTheirIds) {
  ReplayOptions o;
  o.camera = "tof_0";
  o.delay_s = 1;
  o.duration_s = 30;
  std::size_t regions = 0, right = 0;
  const auto r = replay(scenario("tof_lab_pair.yaml"), o, {},
                        [&](const Segmentation& s, const std::vector<std::uint16_t>& truth) {
                          for (std::size_t k = 0; k < s.regions.size(); ++k) {
                            std::map<std::uint16_t, std::size_t> under;
                            for (std::size_t i = 0; i < s.mask.size(); ++i) {
                              if (s.mask[i] == k + 1) ++under[truth[i]];
                            }
                            const auto most = std::max_element(
                                under.begin(), under.end(),
                                [](const auto& a, const auto& b) { return a.second < b.second; });
                            ++regions;
                            right += most != under.end() && most->first == s.regions[k].target_id;
                          }
                        });
  expect_goal(r);
  ASSERT_GT(regions, 1000U);
  EXPECT_GE(static_cast<double>(right) / static_cast<double>(regions), 0.98)
      << right << " of " << regions << " regions carry the id of the person under them";
}

// The pmd_s3's 40 x 30 degree view loses both walking people at every lap. A person walking back
// in is found as they enter from the ground truth's last sighting, moved on (entry_prediction_s),
// not only a second later when the ground truth of the entry arrives (subset 2 recall 0.936
// without entry prediction).
TEST(ToFPropagatorOnTheSimulator, TwoPeopleWalkingInAndOutOfANarrowView) {
  ReplayOptions o;
  o.camera = "pmd_0";
  o.delay_s = 1;
  const auto predicted = replay(scenario("tof_lab_pair.yaml"), o);
  o.propagator.entry_prediction_s = 0;
  const auto seed = replay(scenario("tof_lab_pair.yaml"), o);
  expect_goal(predicted);
  EXPECT_GT(predicted.after_first_truth.recall(), seed.after_first_truth.recall() + 0.01);
  EXPECT_GT(predicted.stats.entries_predicted, 0U);
  EXPECT_EQ(seed.stats.entries_predicted, 0U);
}

// Opposite the Kinect, with only what the Kinect sees as ground truth (its front, the ToF's
// back): correspondences rest on the parts both see, the refinement finds the rest.
TEST(ToFPropagatorOnTheSimulator, OppositeTheKinectWithTheKinectsView) {
  ReplayOptions o;
  o.camera = "tof_180";
  o.truth_camera = "kinect";
  o.delay_s = 1;
  o.duration_s = 30;
  const auto r = replay(scenario("tof_lab.yaml"), o);
  const auto t = tracked(r);
  EXPECT_GE(t.precision(), 0.9);
  EXPECT_GE(t.recall(), 0.85);
}

// 135 degrees from the Kinect, with only what the Kinect sees as ground truth: where the person
// stops, the correspondences cover their legs, and the refinement must reach the rest across a
// band where the camera never had a return (a no-return pixel measured now is foreground) and
// must keep the background from learning the parts the ground truth leaves out (the key frame's
// own map is masked too). Without either: subset 2 recall 0.886.
TEST(ToFPropagatorOnTheSimulator, ThreeQuartersAroundFromTheKinectWithTheKinectsView) {
  ReplayOptions o;
  o.camera = "tof_135";
  o.truth_camera = "kinect";
  o.delay_s = 1;
  const auto r = replay(scenario("tof_lab.yaml"), o);
  expect_goal(r);
}

}  // namespace
}  // namespace ptg::tof
