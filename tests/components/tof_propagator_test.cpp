// The ToF propagator (seed 000) on synthetic frames: it follows a ground truth forward and labels
// the target; every bad input (sizes, order, NaN depth, saturated amplitude, ground
// truth too old, from the future, empty); thinning; the ring buffer's bounds and its memory at
// 10 s of 160 fps. The accuracy on the simulator is tof_accuracy_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "components/tof/core/propagator.hpp"

namespace ptg::tof {
namespace {

// A synthetic camera: a floor 3 m away with a textured amplitude, a 20 x 30 px "person" 1 m
// nearer that moves one pixel right per frame.
struct SyntheticCamera {
  static constexpr int kW = 64;
  static constexpr int kH = 48;
  static constexpr float kF = 60;  // px
  std::vector<float> depth, x, y;
  std::vector<std::uint16_t> amplitude;
  int person_x = 10;

  ToFInput frame(std::int64_t stamp_ns) {
    const auto n = static_cast<std::size_t>(kW * kH);
    depth.assign(n, 3.0F);
    amplitude.resize(n);
    x.resize(n);
    y.resize(n);
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) {
        const auto i = static_cast<std::size_t>(v * kW + u);
        const bool person = u >= person_x && u < person_x + 20 && v >= 10 && v < 40;
        depth[i] = person ? 2.0F : 3.0F;
        // Texture that moves with whatever it is painted on.
        const int tu = person ? u - person_x : u;
        amplitude[i] =
            static_cast<std::uint16_t>(3000 + 1500 * ((tu / 3 + v / 3) % 2) + (person ? 6000 : 0));
        x[i] = (static_cast<float>(u) - kW / 2.0F) / kF * depth[i];
        y[i] = (static_cast<float>(v) - kH / 2.0F) / kF * depth[i];
      }
    }
    return organized_frame(stamp_ns, kW, kH, depth, amplitude, x, y);
  }

  // The person's surface, as the ground truth gives it (world = camera here).
  std::vector<GroundTruthPerson> truth() const {
    GroundTruthPerson p;
    p.id = 7;
    for (int v = 10; v < 40; ++v) {
      for (int u = person_x; u < person_x + 20; ++u) {
        p.points.emplace_back((static_cast<float>(u) - kW / 2.0F) / kF * 2.0F,
                              (static_cast<float>(v) - kH / 2.0F) / kF * 2.0F, 2.0F);
      }
    }
    return {p};
  }
};

std::size_t person_pixels(const Segmentation& s) {
  return static_cast<std::size_t>(
      std::count_if(s.mask.begin(), s.mask.end(), [](std::uint8_t m) { return m != 0; }));
}

constexpr std::int64_t kPeriodNs = 25'000'000;  // 40 fps

TEST(ToFPropagator, FollowsTheGroundTruthForwardAndLabelsTheTarget) {
  Propagator p;
  SyntheticCamera camera;
  // Frames 0..9; the ground truth of frame 2 arrives after frame 9.
  std::vector<std::vector<GroundTruthPerson>> truth_of;
  for (int k = 0; k < 10; ++k) {
    const auto s = p.on_frame(camera.frame(k * kPeriodNs));
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->tracking);
    EXPECT_EQ(person_pixels(*s), 0U);
    truth_of.push_back(camera.truth());
    ++camera.person_x;
  }
  EXPECT_EQ(p.on_ground_truth(2 * kPeriodNs, truth_of[2]), GroundTruthResult::kApplied);
  const auto s = p.on_frame(camera.frame(10 * kPeriodNs));
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->tracking);
  ASSERT_EQ(s->regions.size(), 1U);
  EXPECT_EQ(s->regions[0].target_id, 7U);
  EXPECT_EQ(s->ground_truth_stamp_ns, 2 * kPeriodNs);
  // The person is 600 px at x = 20..39 now: found where it is, not where the truth saw it.
  std::size_t inside = 0, outside = 0;
  for (int v = 0; v < SyntheticCamera::kH; ++v) {
    for (int u = 0; u < SyntheticCamera::kW; ++u) {
      if (s->mask[static_cast<std::size_t>(v * SyntheticCamera::kW + u)] == 0) continue;
      const bool person = u >= camera.person_x && u < camera.person_x + 20 && v >= 10 && v < 40;
      ++(person ? inside : outside);
    }
  }
  // Where the person stood at the key frame the background is not known yet (it was masked);
  // there only the propagated map counts, and 8 splats leave its edges a little short.
  EXPECT_GE(inside, 540U);
  EXPECT_LE(outside, 10U);
  EXPECT_NEAR(s->regions[0].centroid.z(), 2.0, 0.01);
  EXPECT_EQ(s->points.size(), inside + outside);
  EXPECT_EQ(p.stats().propagated_frames, 7U);  // frames 3..9
}

// The person starts 40 px left of the view and walks in at 1 px a frame (1.3 m/s at 2 m). Both
// ground truths saw them outside the view; the second arrives 16 frames late. Predicted on from
// the two, they are found as they walk in; as seed 000 (entry_prediction_s 0) they are not, until
// a ground truth sees them inside.
std::size_t pixels_found_walking_in(double entry_prediction_s, std::size_t* outside = nullptr,
                                    std::uint32_t* target = nullptr) {
  PropagatorConfig config;
  config.entry_prediction_s = entry_prediction_s;
  Propagator p(config);
  SyntheticCamera camera;
  camera.person_x = -40;
  std::vector<std::vector<GroundTruthPerson>> truth_of;
  std::optional<Segmentation> last;
  for (int k = 0; k <= 45; ++k) {
    last = p.on_frame(camera.frame(k * kPeriodNs));
    truth_of.push_back(camera.truth());
    if (k == 16) {
      EXPECT_EQ(p.on_ground_truth(0, truth_of[0]), GroundTruthResult::kApplied);
    }
    if (k == 30) {
      EXPECT_EQ(p.on_ground_truth(14 * kPeriodNs, truth_of[14]), GroundTruthResult::kApplied);
    }
    ++camera.person_x;
  }
  --camera.person_x;  // where the person was in the last frame: fully in view at x = 5..24
  std::size_t inside = 0;
  std::size_t elsewhere = 0;
  for (int v = 0; v < SyntheticCamera::kH; ++v) {
    for (int u = 0; u < SyntheticCamera::kW; ++u) {
      if (last->mask[static_cast<std::size_t>(v * SyntheticCamera::kW + u)] == 0) continue;
      const bool person = u >= camera.person_x && u < camera.person_x + 20 && v >= 10 && v < 40;
      ++(person ? inside : elsewhere);
    }
  }
  if (outside != nullptr) *outside = elsewhere;
  if (target != nullptr && !last->regions.empty()) *target = last->regions[0].target_id;
  EXPECT_EQ(p.stats().entries_predicted > 0, entry_prediction_s > 0);
  return inside;
}

TEST(ToFPropagator, APersonWalkingIntoTheViewIsFoundFromTheirLastSighting) {
  std::size_t outside = 0;
  std::uint32_t target = 0;
  EXPECT_GE(pixels_found_walking_in(1.5, &outside, &target), 570U);  // of 600
  EXPECT_LE(outside, 10U);
  EXPECT_EQ(target, 7U);
  EXPECT_EQ(pixels_found_walking_in(0), 0U);
}

TEST(ToFPropagator, RefusesFramesOfTheWrongSizeOrOrderAndSkipsBadPixels) {
  Propagator p;
  SyntheticCamera camera;
  auto f = camera.frame(0);
  auto short_depth = camera.depth;
  short_depth.pop_back();
  f.depth = short_depth;
  EXPECT_FALSE(p.on_frame(f));
  EXPECT_EQ(p.stats().frames_refused, 1U);
  ASSERT_TRUE(p.on_frame(camera.frame(kPeriodNs)));
  EXPECT_FALSE(p.on_frame(camera.frame(kPeriodNs)));  // the same stamp again
  EXPECT_FALSE(p.on_frame(camera.frame(0)));          // older
  EXPECT_EQ(p.stats().frames_out_of_order, 2U);
  EXPECT_EQ(p.buffered_frames(), 1U);

  // NaN depth and saturated amplitude over the person: never selected, counted.
  EXPECT_EQ(p.on_ground_truth(kPeriodNs, camera.truth()), GroundTruthResult::kApplied);
  auto bad = camera.frame(2 * kPeriodNs);
  auto depth = camera.depth;
  auto amplitude = camera.amplitude;
  for (int v = 10; v < 25; ++v) {
    for (int u = 0; u < SyntheticCamera::kW; ++u) {
      const auto i = static_cast<std::size_t>(v * SyntheticCamera::kW + u);
      if (v < 18)
        depth[i] = std::numeric_limits<float>::quiet_NaN();
      else
        amplitude[i] = 65535;
    }
  }
  bad.depth = depth;
  bad.amplitude = amplitude;
  const auto s = p.on_frame(bad);
  ASSERT_TRUE(s);
  EXPECT_GT(person_pixels(*s), 200U);  // the rows below are still the person
  for (int v = 10; v < 25; ++v) {
    for (int u = 0; u < SyntheticCamera::kW; ++u) {
      EXPECT_EQ(s->mask[static_cast<std::size_t>(v * SyntheticCamera::kW + u)], 0) << u << "," << v;
    }
  }
  EXPECT_EQ(p.stats().invalid_pixels, 8U * SyntheticCamera::kW);
  EXPECT_EQ(p.stats().saturated_pixels, 7U * SyntheticCamera::kW);
  for (const auto& q : s->points) EXPECT_TRUE(q.allFinite());
}

TEST(ToFPropagator, GroundTruthOutsideTheBufferIsRefusedAndCounted) {
  PropagatorConfig config;
  config.max_delay_s = 0.5;
  Propagator p(config);
  SyntheticCamera camera;
  EXPECT_EQ(p.on_ground_truth(0, camera.truth()), GroundTruthResult::kNoFrames);
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(p.on_frame(camera.frame(k * kPeriodNs)));
  // 1 s of frames, 0.5 s kept.
  EXPECT_LE(p.newest_stamp_ns() - p.oldest_stamp_ns(), 500'000'000);
  EXPECT_EQ(p.on_ground_truth(5 * kPeriodNs, camera.truth()), GroundTruthResult::kOlderThanBuffer);
  EXPECT_EQ(p.stats().ground_truth_too_old, 1U);
  // 2 s ahead of the newest frame: the clocks disagree.
  EXPECT_EQ(p.on_ground_truth(39 * kPeriodNs + 2'000'000'000, camera.truth()),
            GroundTruthResult::kFromTheFuture);
  EXPECT_EQ(p.stats().ground_truth_future, 1U);
  EXPECT_NEAR(p.stats().last_ground_truth_skew_s, 2.0, 1e-9);
  EXPECT_FALSE(p.on_frame(camera.frame(50 * kPeriodNs))->tracking);
}

TEST(ToFPropagator, AnEmptyGroundTruthClearsTheMap) {
  PropagatorConfig every;
  every.max_ground_truth_hz = 0;  // two ground truths 50 ms apart
  Propagator p(every);
  SyntheticCamera camera;
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(p.on_frame(camera.frame(k * kPeriodNs)));
  ASSERT_EQ(p.on_ground_truth(kPeriodNs, camera.truth()), GroundTruthResult::kApplied);
  EXPECT_GT(person_pixels(*p.on_frame(camera.frame(3 * kPeriodNs))), 500U);
  ASSERT_EQ(p.on_ground_truth(3 * kPeriodNs, {}), GroundTruthResult::kApplied);
  const auto s = p.on_frame(camera.frame(4 * kPeriodNs));
  EXPECT_EQ(person_pixels(*s), 0U);
  EXPECT_TRUE(s->regions.empty());
  EXPECT_EQ(p.stats().ground_truth_empty, 1U);
}

TEST(ToFPropagator, ThinsGroundTruthToItsRate) {
  PropagatorConfig config;
  config.max_ground_truth_hz = 5;
  Propagator p(config);
  SyntheticCamera camera;
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(p.on_frame(camera.frame(k * kPeriodNs)));
  std::size_t applied = 0;
  for (int k = 0; k < 40; ++k) {
    applied += p.on_ground_truth(k * kPeriodNs, camera.truth()) == GroundTruthResult::kApplied;
  }
  EXPECT_EQ(applied, 5U);  // 1 s of ground truth at 40 Hz, one per 0.2 s
  EXPECT_EQ(p.stats().ground_truth_thinned, 35U);
}

// The goal: 10 s at 160 fps of 160x120 under 256 MB. The buffer drops what is older than
// max_delay_s and never holds more than max_frames.
TEST(ToFPropagator, TenSecondsAt160FpsStayUnder256MB) {
  PropagatorConfig config;
  config.max_delay_s = 10;
  Propagator p(config);
  constexpr int kW = 160, kH = 120;
  const auto n = static_cast<std::size_t>(kW * kH);
  std::vector<float> depth(n, 2.5F), x(n), y(n);
  std::vector<std::uint16_t> amplitude(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = (static_cast<float>(i % kW) - 80.0F) / 90.0F * 2.5F;
    y[i] = (static_cast<float>(i / kW) - 60.0F) / 90.0F * 2.5F;
    amplitude[i] = static_cast<std::uint16_t>(2000 + (i * 7919) % 3000);
  }
  constexpr std::int64_t kPeriod = 6'250'000;  // 160 fps
  for (int k = 0; k < 1700; ++k) {
    ASSERT_TRUE(p.on_frame(organized_frame(k * kPeriod, kW, kH, depth, amplitude, x, y)));
  }
  EXPECT_EQ(p.buffered_frames(), 1600U);  // max_frames: 10 s at 160 fps
  EXPECT_LT(p.buffer_bytes(), 256U * 1000 * 1000);
  EXPECT_GT(p.buffer_bytes(), 1600U * n * 8);  // 8 bytes a pixel, nothing left out
  std::printf("ring buffer: %zu frames of %dx%d, %.1f MB\n", p.buffered_frames(), kW, kH,
              static_cast<double>(p.buffer_bytes()) / 1e6);
}

TEST(ToFPropagator, BadConfigIsRefusedByName) {
  PropagatorConfig c;
  c.distance_m = 0;
  EXPECT_THROW(
      {
        try {
          Propagator p(c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("distance_m"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace ptg::tof
