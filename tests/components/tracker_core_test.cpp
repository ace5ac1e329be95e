// The tracker's core: assignment, the constant-velocity filter, and the multi-camera tracker's
// lifecycle, ordering and refusals, driven by hand-made detections.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "components/tracker/core/kalman.hpp"
#include "components/tracker/core/tracker.hpp"
#include "components/util/core/assignment.hpp"

namespace ptg::tracking {
namespace {

using util::CostMatrix;
using util::greedy;
using util::hungarian;
using util::kUnassigned;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kFrame = 33 * kMs;

CostMatrix matrix(std::size_t rows, std::size_t cols, std::initializer_list<double> values) {
  CostMatrix m(rows, cols, 0);
  m.cost.assign(values);
  return m;
}

TEST(Assignment, HungarianFindsTheGlobalOptimumWhereGreedyDoesNot) {
  // Greedy takes the 1.0 first and is left with 10; the optimum pairs 2 + 2.
  const auto c = matrix(2, 2, {1.0, 2.0, 2.0, 10.0});
  EXPECT_EQ(hungarian(c, 100), (std::vector<int>{1, 0}));
  EXPECT_EQ(greedy(c, 100), (std::vector<int>{0, 1}));
}

TEST(Assignment, TheGateRefusesPairsAndMaximisesTheAllowedOnes) {
  const auto c = matrix(3, 2, {1, 2, 2, 4, 0.5, 9});
  EXPECT_EQ(hungarian(c, 5), (std::vector<int>{1, kUnassigned, 0}));
  EXPECT_EQ(hungarian(c, 1.5), (std::vector<int>{kUnassigned, kUnassigned, 0}));
  // Two pairs within the gate beat one cheaper pair.
  const auto d = matrix(2, 2, {0.1, 0.9, 0.9, 50});
  EXPECT_EQ(hungarian(d, 1.0), (std::vector<int>{1, 0}));
  const auto nan = matrix(1, 2, {std::numeric_limits<double>::quiet_NaN(), 3});
  EXPECT_EQ(hungarian(nan, 5), (std::vector<int>{1}));
  EXPECT_EQ(greedy(nan, 5), (std::vector<int>{1}));
}

TEST(Assignment, AgreesWithBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 10);
  for (int round = 0; round < 200; ++round) {
    const std::size_t rows = 1 + rng() % 5;
    const std::size_t cols = 1 + rng() % 5;
    CostMatrix c(rows, cols, 0);
    for (auto& v : c.cost) v = u(rng);
    const double gate = 6.0;
    const auto got = hungarian(c, gate);
    std::set<int> cols_used;
    int got_pairs = 0;
    double got_cost = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      if (got[r] == kUnassigned) continue;
      EXPECT_TRUE(cols_used.insert(got[r]).second);
      EXPECT_LE(c.at(r, static_cast<std::size_t>(got[r])), gate);
      ++got_pairs;
      got_cost += c.at(r, static_cast<std::size_t>(got[r]));
    }
    // Brute force over every partial injection rows -> cols (cols + 1 choices per row).
    int best_pairs = -1;
    double best_cost = 0;
    std::vector<int> choice(rows, 0);
    while (true) {
      std::set<int> seen;
      bool valid = true;
      int pairs = 0;
      double cost = 0;
      for (std::size_t r = 0; r < rows && valid; ++r) {
        if (choice[r] == static_cast<int>(cols)) continue;
        valid =
            seen.insert(choice[r]).second && c.at(r, static_cast<std::size_t>(choice[r])) <= gate;
        ++pairs;
        cost += c.at(r, static_cast<std::size_t>(choice[r]));
      }
      if (valid && (pairs > best_pairs || (pairs == best_pairs && cost < best_cost))) {
        best_pairs = pairs;
        best_cost = cost;
      }
      std::size_t k = 0;
      while (k < rows && ++choice[k] > static_cast<int>(cols)) choice[k++] = 0;
      if (k == rows) break;
    }
    ASSERT_EQ(got_pairs, best_pairs) << "round " << round;
    ASSERT_NEAR(got_cost, best_cost, 1e-9) << "round " << round;
  }
}

TEST(Kalman, OnePredictionOverDtEqualsRepeatedPredictions) {
  NoiseParams noise;
  ConstantVelocityFilter once({1, 2}, noise, 1.0);
  ConstantVelocityFilter repeated({1, 2}, noise, 1.0);
  once.update({1.1, 2.0});
  repeated.update({1.1, 2.0});
  once.predict(0.3);
  for (int i = 0; i < 10; ++i) repeated.predict(0.03);
  EXPECT_TRUE(once.state().isApprox(repeated.state(), 1e-12));
  EXPECT_TRUE(once.covariance().isApprox(repeated.covariance(), 1e-9));
}

TEST(Kalman, LearnsAVelocityAndShrinksItsUncertainty) {
  NoiseParams noise;
  noise.measurement_cov = Eigen::Matrix2d::Identity() * 1e-4;
  ConstantVelocityFilter f({0, 0}, noise, 1.0);
  const double before = f.covariance()(0, 0);
  for (int k = 1; k <= 60; ++k) {
    f.predict(0.033);
    f.update({1.2 * 0.033 * k, -0.5 * 0.033 * k});
  }
  EXPECT_NEAR(f.velocity().x(), 1.2, 0.05);
  EXPECT_NEAR(f.velocity().y(), -0.5, 0.05);
  EXPECT_LT(f.covariance()(0, 0), before);
  const auto in = f.innovation(f.position() + Eigen::Vector2d(0.1, 0));
  EXPECT_GT(in.mahalanobis2, 9.21);  // 10 cm is far when the filter is this sure
}

DetectionBatch batch(std::int64_t stamp, std::string source, std::uint64_t seq,
                     const std::vector<Eigen::Vector2d>& points, double confidence = 0.9) {
  DetectionBatch b;
  b.stamp_ns = stamp;
  b.source = std::move(source);
  b.sequence = seq;
  for (const auto& p : points) b.items.push_back({{p.x(), p.y(), 0.9}, 1.75, confidence});
  return b;
}

std::vector<TrackSnapshot> confirmed(const MultiTargetTracker::Output& out) {
  std::vector<TrackSnapshot> c;
  for (const auto& t : out.tracks) {
    if (t.state == TrackState::kConfirmed) c.push_back(t);
  }
  return c;
}

TrackerConfig quick_config() {
  TrackerConfig c;
  c.reorder_window_s = 0.05;
  return c;
}

TEST(Tracker, OnePersonWalkingIsOneConfirmedTrackWithItsVelocity) {
  MultiTargetTracker tracker(quick_config());
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.03);
  MultiTargetTracker::Output out;
  for (int k = 0; k < 90; ++k) {
    const double t = 0.033 * k;
    tracker.add(batch(k * kFrame, "cam", k, {{1 + 1.0 * t + noise(rng), 2 + noise(rng)}}),
                k * kFrame);
    out = tracker.advance(k * kFrame + 50 * kMs);
  }
  const auto c = confirmed(out);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].id, 1U);
  EXPECT_NEAR(c[0].velocity.x(), 1.0, 0.25);
  EXPECT_NEAR(c[0].height_m, 1.75, 1e-9);
  EXPECT_EQ(out.stamp_ns, 89 * kFrame);  // tracks describe now - window
  EXPECT_EQ(tracker.counters().tracks_started, 1U);
}

TEST(Tracker, TentativeConfirmedLostDeleted) {
  auto config = quick_config();
  config.confirm_hits = 3;
  config.lost_after_s = 0.5;
  config.delete_after_s = 2.0;
  MultiTargetTracker tracker(config);
  for (int k = 0; k < 2; ++k) tracker.add(batch(k * kFrame, "cam", k, {{1, 1}}), k * kFrame);
  auto out = tracker.advance(kFrame + 50 * kMs);
  ASSERT_EQ(out.tracks.size(), 1U);
  EXPECT_EQ(out.tracks[0].state, TrackState::kTentative);
  tracker.add(batch(2 * kFrame, "cam", 2, {{1, 1}}), 2 * kFrame);
  out = tracker.advance(2 * kFrame + 50 * kMs);
  EXPECT_EQ(out.tracks[0].state, TrackState::kConfirmed);
  out = tracker.advance(2 * kFrame + 50 * kMs + 600 * kMs);
  ASSERT_EQ(out.tracks.size(), 1U);
  EXPECT_EQ(out.tracks[0].state, TrackState::kLost);
  out = tracker.advance(2 * kFrame + 50 * kMs + 2100 * kMs);
  EXPECT_TRUE(out.tracks.empty());
  EXPECT_EQ(tracker.counters().tracks_deleted, 1U);
}

TEST(Tracker, KeepsItsIdAcrossMissedFramesAndComesBackFromLost) {
  MultiTargetTracker tracker(quick_config());
  MultiTargetTracker::Output out;
  std::uint64_t seq = 0;
  for (int k = 0; k < 120; ++k) {
    const bool seen = k < 30 || k >= 55;  // 0.8 s without a detection: lost, then found
    const double x = 0.5 + 0.8 * 0.033 * k;
    if (seen) tracker.add(batch(k * kFrame, "cam", seq++, {{x, 1}}), k * kFrame);
    out = tracker.advance(k * kFrame + 50 * kMs);
    if (k == 52) {
      ASSERT_EQ(out.tracks.size(), 1U);
      EXPECT_EQ(out.tracks[0].state, TrackState::kLost);
      EXPECT_NEAR(out.tracks[0].position.x(), 0.5 + 0.8 * 0.033 * 51, 0.2);  // predicted
    }
  }
  const auto c = confirmed(out);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].id, 1U);
  EXPECT_EQ(tracker.counters().tracks_started, 1U);
}

TEST(Tracker, TwoCamerasSeeingOnePersonMakeOneTrack) {
  MultiTargetTracker tracker(quick_config());
  MultiTargetTracker::Output out;
  for (int k = 0; k < 60; ++k) {
    const double x = 1 + 0.033 * k;
    // The cameras disagree by 25 cm (calibration) and are 10 ms apart.
    tracker.add(batch(k * kFrame, "left", k, {{x, 2}}), k * kFrame);
    tracker.add(batch(k * kFrame + 10 * kMs, "right", k, {{x + 0.25, 2}}), k * kFrame);
    out = tracker.advance(k * kFrame + 50 * kMs);
  }
  EXPECT_EQ(out.tracks.size(), 1U);
  EXPECT_EQ(tracker.counters().tracks_started, 1U);
}

TEST(Tracker, DuplicateTracksOfOnePersonAreMergedIntoTheOlderId) {
  auto config = quick_config();
  config.duplicate_radius_m = 0.4;
  config.merge_after_s = 0.3;
  MultiTargetTracker tracker(config);
  MultiTargetTracker::Output out;
  for (int k = 0; k < 60; ++k) {
    // Two tracks 1 m apart drift together (two cameras that disagreed, then agree).
    const double gap = std::max(0.1, 1.0 - 0.05 * k);
    tracker.add(batch(k * kFrame, "cam", k, {{2, 2}, {2 + gap, 2}}), k * kFrame);
    out = tracker.advance(k * kFrame + 50 * kMs);
  }
  ASSERT_EQ(confirmed(out).size(), 1U);
  EXPECT_EQ(confirmed(out)[0].id, 1U);
  EXPECT_EQ(tracker.counters().merged_tracks, 1U);
}

TEST(Tracker, CrossingPeopleKeepTheirIds) {
  for (const auto method : {Association::kHungarian, Association::kGreedy}) {
    auto config = quick_config();
    config.association = method;
    MultiTargetTracker tracker(config);
    MultiTargetTracker::Output out;
    for (int k = 0; k < 120; ++k) {
      const double t = 0.033 * k;
      // Diagonals passing at t = 2.6 s, 0.6 m apart at the closest (side by side in passing).
      tracker.add(batch(k * kFrame, "cam", k, {{1 + t, 1 + 0.5 * t}, {1.6 + t, 3.6 - 0.5 * t}}),
                  k * kFrame);
      out = tracker.advance(k * kFrame + 50 * kMs);
    }
    const auto c = confirmed(out);
    ASSERT_EQ(c.size(), 2U);
    for (const auto& track : c) {
      // Track 1 started at y = 1 and must still be heading up.
      EXPECT_EQ(track.velocity.y() > 0, track.id == 1U) << static_cast<int>(method);
    }
    EXPECT_EQ(tracker.counters().tracks_started, 2U);
  }
}

TEST(Tracker, FusesInStampOrderWithinTheWindowAndCountsLateMessages) {
  auto config = quick_config();
  config.reorder_window_s = 0.1;
  MultiTargetTracker in_order(config);
  MultiTargetTracker shuffled(config);
  for (int k = 0; k < 30; ++k) in_order.add(batch(k * kFrame, "a", k, {{1 + 0.03 * k, 1}}), 0);
  // The same messages, pairwise swapped (two hosts with different network delays).
  for (int k = 0; k < 30; k += 2) {
    shuffled.add(batch((k + 1) * kFrame, "a", k + 1, {{1 + 0.03 * (k + 1), 1}}), 0);
    shuffled.add(batch(k * kFrame, "a", k, {{1 + 0.03 * k, 1}}), 0);
  }
  const auto a = in_order.advance(29 * kFrame + 100 * kMs);
  const auto b = shuffled.advance(29 * kFrame + 100 * kMs);
  ASSERT_EQ(a.tracks.size(), 1U);
  ASSERT_EQ(b.tracks.size(), 1U);
  EXPECT_TRUE(a.tracks[0].position.isApprox(b.tracks[0].position, 1e-12));
  EXPECT_FALSE(shuffled.add(batch(10 * kFrame, "b", 0, {{1, 1}}), 30 * kFrame));
  EXPECT_EQ(shuffled.counters().late_messages, 1U);
  // How late it was on arrival, for the hint to widen the window: the oldest such.
  EXPECT_NEAR(shuffled.counters().latest_late_s, 20 * kFrame * 1e-9, 1e-9);
  EXPECT_FALSE(shuffled.add(batch(20 * kFrame, "b", 1, {{1, 1}}), 30 * kFrame));
  EXPECT_NEAR(shuffled.counters().latest_late_s, 20 * kFrame * 1e-9, 1e-9);
}

TEST(Tracker, RefusesBadInputAndCountsIt) {
  MultiTargetTracker tracker(quick_config());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto b = batch(0, "cam", 1, {{1, 1}});
  b.items.push_back({{nan, 1, 1}, 1.7, 0.9});
  b.items.push_back({{2, 2, 1}, nan, 0.9});
  b.items.push_back({{3, 3, 1}, 1.7, std::numeric_limits<double>::infinity()});
  EXPECT_TRUE(tracker.add(b, 0));
  EXPECT_FALSE(tracker.add(batch(kFrame, "cam", 1, {{1, 1}}), 0));         // same sequence number
  EXPECT_TRUE(tracker.add(batch(kFrame, "cam", 0, {{1, 1}}), 0));          // a restarted source
  EXPECT_FALSE(tracker.add(batch(3'000'000'000, "cam", 2, {{1, 1}}), 0));  // 3 s in the future
  // A flood: 10,000 detections in one message.
  DetectionBatch flood;
  flood.stamp_ns = 2 * kFrame;
  flood.source = "noisy";
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 50);
  for (int i = 0; i < 10000; ++i) flood.items.push_back({{u(rng), u(rng), 1}, 1.7, 0.5});
  EXPECT_TRUE(tracker.add(flood, 0));
  auto out = tracker.advance(3 * kFrame + 50 * kMs);
  out = tracker.advance(kFrame);  // the clock stepped back
  const auto& n = tracker.counters();
  EXPECT_EQ(n.invalid_detections, 3U);
  EXPECT_EQ(n.duplicate_messages, 1U);
  EXPECT_EQ(n.future_messages, 1U);
  EXPECT_EQ(n.flood_dropped, 10000U - 256U);
  EXPECT_EQ(n.clock_backwards, 1U);
  EXPECT_LE(out.tracks.size(), 64U);
  EXPECT_GT(n.refused_new + n.suppressed_new, 0U);
  EXPECT_EQ(out.stamp_ns, 3 * kFrame);  // time did not rewind
}

TEST(Tracker, StrayDetectionsNeitherReviveNorKeepALostTrack) {
  auto config = quick_config();
  config.lost_after_s = 0.5;
  config.delete_after_s = 2.0;
  MultiTargetTracker tracker(config);
  std::uint64_t seq = 0;
  for (int k = 0; k < 10; ++k) tracker.add(batch(k * kFrame, "cam", seq++, {{2, 2}}), k * kFrame);
  auto out = tracker.advance(9 * kFrame + 50 * kMs);
  ASSERT_EQ(confirmed(out).size(), 1U);
  // The person is gone; every 0.3 s a false detection falls 0.3 m from where they were.
  const std::int64_t last = 9 * kFrame;
  bool deleted = false;
  for (std::int64_t t = last + 300 * kMs; t < last + 4000 * kMs; t += 300 * kMs) {
    tracker.add(batch(t, "cam", seq++, {{2.3, 2}}), t);
    out = tracker.advance(t + 50 * kMs);
    EXPECT_TRUE(confirmed(out).empty() || t < last + 500 * kMs) << "revived at " << t - last;
    const bool present = std::any_of(out.tracks.begin(), out.tracks.end(),
                                     [](const TrackSnapshot& s) { return s.id == 1U; });
    if (t - last > 2100 * kMs) deleted = deleted || !present;
  }
  EXPECT_TRUE(deleted);  // 2 s after its last confirmed detection, whatever it caught since
}

TEST(Tracker, ATentativeTrackUnseenPastTheConfirmGapIsDeleted) {
  auto config = quick_config();
  config.confirm_gap_s = 0.2;
  MultiTargetTracker tracker(config);
  tracker.add(batch(0, "cam", 0, {{1, 1}}), 0);
  auto out = tracker.advance(50 * kMs);
  ASSERT_EQ(out.tracks.size(), 1U);
  out = tracker.advance(300 * kMs);  // 0.25 s after its only detection
  EXPECT_TRUE(out.tracks.empty());
  // A detection arriving later near that place starts a new track: no inherited history.
  tracker.add(batch(300 * kMs, "cam", 1, {{1.5, 1}}), 300 * kMs);
  out = tracker.advance(350 * kMs);
  ASSERT_EQ(out.tracks.size(), 1U);
  EXPECT_EQ(out.tracks[0].id, 2U);
}

TEST(Tracker, ABadConfigurationNamesTheField) {
  TrackerConfig c;
  c.delete_after_s = 0.1;
  c.confirm_hits = 0;
  try {
    MultiTargetTracker tracker(c);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("delete_after_s"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("confirm_hits"), std::string::npos);
  }
}

}  // namespace
}  // namespace ptg::tracking
