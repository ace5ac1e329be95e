// The ToF propagator's background model (seed 000 section 3.2) on synthetic 160 x 120 depth
// frames: a slanted back wall with seeded Gaussian depth noise, people as boxes of pixels nearer
// than it, a swinging door as a block alternating between two depths.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "components/tof/core/background_model.hpp"

namespace ptg::tof {
namespace {

constexpr int kW = 160;
constexpr int kH = 120;
constexpr std::size_t kN = static_cast<std::size_t>(kW) * kH;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Region {
  int x0 = 0;
  int y0 = 0;
  int w = 0;
  int h = 0;
  bool contains(int x, int y) const { return x >= x0 && x < x0 + w && y >= y0 && y < y0 + h; }
  std::size_t size() const { return static_cast<std::size_t>(w) * h; }
};

// A person 20 x 40 pixels (about 0.5 x 1 m at 3 m with a 160 x 120 ToF camera).
constexpr Region kPerson{70, 40, 20, 40};

std::size_t index(int x, int y) {
  return static_cast<std::size_t>(y) * kW + x;
}

// The back wall: 2.5 m at the left edge to about 3.3 m at the right, tilted down a little.
std::vector<float> wall() {
  std::vector<float> d(kN);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x)
      d[index(x, y)] = 2.5f + 0.005f * static_cast<float>(x) + 0.002f * static_cast<float>(y);
  }
  return d;
}

// Sets the region to `depth`, or moves it by `offset` when depth is NaN and offset is not.
void paint(std::vector<float>& d, const Region& r, float depth, float offset = 0) {
  for (int y = r.y0; y < r.y0 + r.h; ++y) {
    for (int x = r.x0; x < r.x0 + r.w; ++x) {
      float& v = d[index(x, y)];
      v = offset != 0 ? v + offset : depth;
    }
  }
}

std::vector<std::uint8_t> mask_of(const Region& r) {
  std::vector<std::uint8_t> m(kN, 0);
  for (int y = r.y0; y < r.y0 + r.h; ++y) {
    for (int x = r.x0; x < r.x0 + r.w; ++x) m[index(x, y)] = 1;
  }
  return m;
}

class Noise {
 public:
  explicit Noise(float sigma_m, unsigned seed = 42) : noise_(0.0f, sigma_m), rng_(seed) {}
  std::vector<float> operator()(const std::vector<float>& clean) {
    std::vector<float> d = clean;
    for (float& v : d) v += noise_(rng_);
    return d;
  }

 private:
  std::normal_distribution<float> noise_;
  std::mt19937 rng_;
};

// Nothing measured anywhere (the camera saw no return).
std::vector<float> spoil_all(std::vector<float> d) {
  std::fill(d.begin(), d.end(), std::numeric_limits<float>::quiet_NaN());
  return d;
}

std::vector<std::uint8_t> foreground(const DepthBackgroundModel& m, const std::vector<float>& d) {
  std::vector<std::uint8_t> out(kN, 7);  // neither 0 nor 1: every pixel must be written
  m.foreground(d, out);
  return out;
}

struct Count {
  std::size_t inside = 0;
  std::size_t outside = 0;
};

Count count(const std::vector<std::uint8_t>& fg, const Region& r) {
  Count c;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const std::uint8_t v = fg[index(x, y)];
      EXPECT_LE(v, DepthBackgroundModel::kUnknown) << "at " << x << ", " << y;
      (r.contains(x, y) ? c.inside : c.outside) += v != 0 ? 1U : 0U;
    }
  }
  return c;
}

std::size_t total(const std::vector<std::uint8_t>& fg) {
  return count(fg, Region{}).outside;
}

// Everything a model holds that foreground() must not change.
struct Snapshot {
  std::vector<std::uint32_t> updates;
  std::vector<int> components;
  std::vector<DepthBackgroundModel::Component> parts;
  DepthBackgroundModel::Stats stats;

  explicit Snapshot(const DepthBackgroundModel& m) : stats(m.stats()) {
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        updates.push_back(m.updates(x, y));
        components.push_back(m.components(x, y));
        for (int k = 0; k < m.components(x, y); ++k) parts.push_back(m.component(x, y, k));
      }
    }
  }
  bool operator==(const Snapshot& o) const {
    if (updates != o.updates || components != o.components || parts.size() != o.parts.size()) {
      return false;
    }
    for (std::size_t i = 0; i < parts.size(); ++i) {
      // Bitwise: not even a rounding may change.
      const auto bits = [](const DepthBackgroundModel::Component& c) {
        return std::array{std::bit_cast<std::uint32_t>(c.weight),
                          std::bit_cast<std::uint32_t>(c.mean_m),
                          std::bit_cast<std::uint32_t>(c.sigma_m)};
      };
      if (bits(parts[i]) != bits(o.parts[i])) return false;
    }
    return stats.updates == o.stats.updates && stats.updated_samples == o.stats.updated_samples &&
           stats.invalid_samples == o.stats.invalid_samples &&
           stats.excluded_samples == o.stats.excluded_samples;
  }
};

static_assert(
    std::is_invocable_v<decltype(&DepthBackgroundModel::foreground), const DepthBackgroundModel&,
                        std::span<const float>, std::span<std::uint8_t>>,
    "detection must be callable on a const model");

TEST(TofBackground, FastStartLearnsFromTheFirstFrame) {
  DepthBackgroundModel m(kW, kH);
  const auto clean = wall();
  m.update(clean);
  EXPECT_EQ(m.updates(3, 4), 1U);
  ASSERT_EQ(m.components(3, 4), 1);
  const auto c = m.component(3, 4, 0);
  EXPECT_FLOAT_EQ(c.weight, 1.0f);  // alpha = 1 / (0 + 1)
  EXPECT_FLOAT_EQ(c.mean_m, clean[index(3, 4)]);
  EXPECT_FLOAT_EQ(c.sigma_m, 0.05f);  // initial_sigma_m
  EXPECT_EQ(total(foreground(m, clean)), 0U);
  auto person = clean;
  paint(person, kPerson, kNaN, -0.8f);
  const auto fg = count(foreground(m, person), kPerson);
  EXPECT_EQ(fg.inside, kPerson.size());
  EXPECT_EQ(fg.outside, 0U);
}

TEST(TofBackground, StaticNoisySceneIsBackground) {
  for (const bool closer_only : {true, false}) {
    BackgroundConfig config;
    config.closer_only = closer_only;
    DepthBackgroundModel m(kW, kH, config);
    Noise noise(0.01f);
    const auto clean = wall();
    for (int t = 0; t < 50; ++t) m.update(noise(clean));
    std::size_t worst = 0;
    for (int t = 0; t < 20; ++t) worst = std::max(worst, total(foreground(m, noise(clean))));
    std::printf("static 1 cm noise, closer_only %d: worst %zu of %zu pixels foreground\n",
                closer_only, worst, kN);
    EXPECT_LT(worst, kN / 100);
  }
}

TEST(TofBackground, PersonNearerIsForegroundExactlyThere) {
  DepthBackgroundModel m(kW, kH);
  Noise noise(0.01f);
  const auto clean = wall();
  for (int t = 0; t < 50; ++t) m.update(noise(clean));
  auto person = clean;
  paint(person, kPerson, kNaN, -0.8f);
  for (int t = 0; t < 10; ++t) {
    const auto fg = count(foreground(m, noise(person)), kPerson);
    EXPECT_EQ(fg.inside, kPerson.size());
    // Noise at 4 sigma, one-sided: about 3e-5 of the 18400 other pixels.
    EXPECT_LE(fg.outside, 5U);
  }
}

TEST(TofBackground, MaskedUpdateNeverAbsorbsAStandingPerson) {
  BackgroundConfig config;  // history 200
  DepthBackgroundModel learned(kW, kH, config);
  Noise noise(0.01f);
  const auto clean = wall();
  for (int t = 0; t < 300; ++t) learned.update(noise(clean));
  auto person = clean;
  paint(person, kPerson, kNaN, -0.8f);
  const auto mask = mask_of(kPerson);

  DepthBackgroundModel masked = learned;
  DepthBackgroundModel plain = learned;
  int absorbed_at = -1;  // first update after which the plain model calls the person background
  for (int t = 1; t <= 500; ++t) {
    const auto frame = noise(person);
    masked.update(frame, mask);
    plain.update(frame);
    const auto probe = noise(person);
    EXPECT_EQ(count(foreground(masked, probe), kPerson).inside, kPerson.size()) << "update " << t;
    if (absorbed_at < 0 && count(foreground(plain, probe), kPerson).inside == 0) absorbed_at = t;
  }
  std::printf("unmasked: a standing person is background after %d updates (history %.0f)\n",
              absorbed_at, config.history);
  // The plain GMM's failure the mask exists for: the person's component passes 1 - TB = 10 % of
  // the weight after about ln(1 / TB) * history updates.
  EXPECT_GT(absorbed_at, 10);
  EXPECT_LE(absorbed_at, 200);
  EXPECT_EQ(count(foreground(plain, noise(person)), kPerson).inside, 0U);

  // The masked model never learned there, and learned everywhere else.
  EXPECT_EQ(masked.updates(kPerson.x0, kPerson.y0), 300U);
  EXPECT_EQ(masked.updates(kPerson.x0 + kPerson.w - 1, kPerson.y0 + kPerson.h - 1), 300U);
  EXPECT_EQ(masked.updates(0, 0), 800U);
  const auto kept = masked.component(kPerson.x0 + 5, kPerson.y0 + 5, 0);
  EXPECT_NEAR(kept.mean_m, clean[index(kPerson.x0 + 5, kPerson.y0 + 5)], 0.01f);
  EXPECT_GT(kept.weight, 0.9f);
  EXPECT_EQ(masked.stats().excluded_samples, 500U * kPerson.size());
  EXPECT_EQ(masked.stats().updated_samples, 800U * kN - 500U * kPerson.size());
  // When the person leaves, the wall behind is still background for the masked model.
  const auto left = count(foreground(masked, noise(clean)), kPerson);
  EXPECT_EQ(left.inside, 0U);
  EXPECT_LE(left.outside, 5U);
}

TEST(TofBackground, ForegroundDoesNotChangeTheModel) {
  DepthBackgroundModel m(kW, kH);
  Noise noise(0.01f);
  const auto clean = wall();
  auto person = clean;
  paint(person, kPerson, kNaN, -0.8f);
  for (int t = 0; t < 60; ++t) m.update(noise(t % 5 == 0 ? person : clean));  // 2 components
  const std::vector<std::vector<float>> probes = {noise(clean), noise(person), wall()};
  std::vector<std::vector<std::uint8_t>> first;
  first.reserve(probes.size());
  for (const auto& p : probes) first.push_back(foreground(m, p));
  const Snapshot before(m);
  EXPECT_GT(before.parts.size(), kN);  // the person region holds two components
  for (int i = 0; i < 100; ++i) {
    (void)foreground(m, noise(i % 2 == 0 ? person : clean));
  }
  for (std::size_t i = 0; i < probes.size(); ++i) EXPECT_EQ(foreground(m, probes[i]), first[i]);
  EXPECT_TRUE(Snapshot(m) == before);
}

TEST(TofBackground, SwingingDoorKeepsTwoBackgroundComponents) {
  // 3 mm noise: under min_sigma_m, so no sample strays beyond 3 sigma and starts a component.
  DepthBackgroundModel m(kW, kH);
  Noise noise(0.003f);
  const Region door{10, 10, 12, 30};
  auto closed = wall();
  paint(closed, door, 2.0f);
  auto open = wall();
  paint(open, door, 3.2f);
  for (int t = 0; t < 600; ++t) m.update(noise(t % 3 == 2 ? open : closed));
  for (int y = door.y0; y < door.y0 + door.h; ++y) {
    for (int x = door.x0; x < door.x0 + door.w; ++x) {
      ASSERT_EQ(m.components(x, y), 2) << x << ", " << y;
      const auto heavy = m.component(x, y, 0);
      const auto light = m.component(x, y, 1);
      EXPECT_NEAR(heavy.mean_m, 2.0f, 0.01f);
      EXPECT_NEAR(light.mean_m, 3.2f, 0.01f);
      EXPECT_NEAR(heavy.weight, 2.0f / 3, 0.05f);
      EXPECT_NEAR(heavy.weight + light.weight, 1.0f, 1e-5f);
      // Both converged to the noise (clamped at min_sigma_m) from initial_sigma_m = 0.05: the
      // lighter one only through its step alpha / pi_m, 3 x alpha here.
      EXPECT_LE(heavy.sigma_m, 0.011f);
      EXPECT_LE(light.sigma_m, 0.011f);
    }
  }
  EXPECT_EQ(m.components(100, 100), 1);
  EXPECT_EQ(count(foreground(m, noise(closed)), door).inside, 0U);
  EXPECT_EQ(count(foreground(m, noise(open)), door).inside, 0U);
  // In front of the closed door, and in front of the wall behind the open one: foreground.
  for (const float depth : {1.2f, 2.6f}) {
    auto person = open;
    paint(person, door, depth);
    EXPECT_EQ(count(foreground(m, person), door).inside, door.size()) << depth;
  }
  // Behind both (closer_only): background.
  auto behind = open;
  paint(behind, door, 3.8f);
  EXPECT_EQ(count(foreground(m, behind), door).inside, 0U);
}

TEST(TofBackground, ComplexityPriorPrunesToOneComponent) {
  // 100 frames of wall, 5 with an object passing through a block, then the wall again: the
  // object's component loses alpha * cT per update and is dropped; without the prior it would
  // only fade and stay.
  const Region block{30, 30, 8, 8};
  const auto clean = wall();
  auto passing = clean;
  paint(passing, block, kNaN, -1.0f);
  for (const double prior : {0.05, 0.0}) {
    BackgroundConfig config;
    config.complexity_prior = prior;
    DepthBackgroundModel m(kW, kH, config);
    Noise noise(0.003f);
    for (int t = 0; t < 100; ++t) m.update(noise(clean));
    for (int t = 0; t < 5; ++t) m.update(noise(passing));
    EXPECT_EQ(m.components(block.x0, block.y0), 2);
    int pruned_at = -1;
    for (int t = 1; t <= 1500; ++t) {
      m.update(noise(clean));
      if (pruned_at < 0 && m.components(block.x0, block.y0) == 1) pruned_at = t;
    }
    std::printf("complexity prior %.2f: the passing object's component dropped after %d updates\n",
                prior, pruned_at);
    for (int y = block.y0; y < block.y0 + block.h; ++y) {
      for (int x = block.x0; x < block.x0 + block.w; ++x) {
        EXPECT_EQ(m.components(x, y), prior > 0 ? 1 : 2) << x << ", " << y;
      }
    }
    EXPECT_EQ(m.components(0, 0), 1);
    if (prior > 0) {
      EXPECT_GT(pruned_at, 10);
      EXPECT_LT(pruned_at, 300);
      EXPECT_FLOAT_EQ(m.component(block.x0, block.y0, 0).weight, 1.0f);
    }
  }
}

TEST(TofBackground, InvalidPixelsAreNeverForegroundNorLearned) {
  DepthBackgroundModel m(kW, kH);
  const Region holes{5, 5, 10, 10};
  const auto spoil = [&](std::vector<float> frame) {
    paint(frame, holes, kNaN);
    frame[index(100, 7)] = std::numeric_limits<float>::infinity();
    frame[index(101, 7)] = -std::numeric_limits<float>::infinity();
    frame[index(102, 7)] = 0.0f;
    frame[index(103, 7)] = -1.0f;
    return frame;
  };
  const std::size_t invalid = holes.size() + 4;
  Noise noise(0.01f);
  for (int t = 0; t < 50; ++t) m.update(spoil(noise(wall())));
  EXPECT_EQ(m.stats().updates, 50U);
  EXPECT_EQ(m.stats().invalid_samples, 50U * invalid);
  EXPECT_EQ(m.stats().updated_samples, 50U * (kN - invalid));
  EXPECT_EQ(m.stats().excluded_samples, 0U);
  for (const int x : {5, 14, 100, 101, 102, 103}) {
    const int y = x < 100 ? 9 : 7;
    EXPECT_EQ(m.updates(x, y), 0U) << x;
    EXPECT_EQ(m.components(x, y), 0) << x;
  }
  EXPECT_EQ(m.updates(15, 9), 50U);
  // Invalid: not foreground (nothing measured), even nearer than anything.
  const auto fg = foreground(m, spoil(wall()));
  EXPECT_EQ(count(fg, holes).inside, 0U);
  EXPECT_EQ(total(fg), 0U);
  // A measurement where every update measured nothing (no return): nearer than the
  // background, so foreground proper, not merely unknown.
  const auto measured = foreground(m, wall());
  const auto filled = count(measured, holes);
  EXPECT_EQ(filled.inside, holes.size());
  EXPECT_EQ(filled.outside, 4U);
  EXPECT_EQ(measured[index(5, 5)], DepthBackgroundModel::kForeground);
  EXPECT_EQ(measured[index(103, 7)], DepthBackgroundModel::kForeground);
}

TEST(TofBackground, NeverUpdatedPixelsAreForeground) {
  DepthBackgroundModel fresh(kW, kH);
  auto frame = wall();
  frame[index(0, 0)] = kNaN;
  const auto unknown = foreground(fresh, frame);
  EXPECT_EQ(total(unknown), kN - 1);
  EXPECT_EQ(static_cast<std::size_t>(
                std::count(unknown.begin(), unknown.end(), DepthBackgroundModel::kUnknown)),
            kN - 1);

  // Excluded from the first update on, as a person present when the camera starts.
  DepthBackgroundModel m(kW, kH);
  const auto mask = mask_of(kPerson);
  for (int t = 0; t < 20; ++t) m.update(wall(), mask);
  EXPECT_EQ(m.updates(kPerson.x0, kPerson.y0), 0U);
  const auto measured = foreground(m, wall());
  const auto fg = count(measured, kPerson);
  EXPECT_EQ(fg.inside, kPerson.size());
  EXPECT_EQ(fg.outside, 0U);
  EXPECT_EQ(m.stats().excluded_samples, 20U * kPerson.size());
  // Masked, never measured empty: the background there is not known (it may be floor).
  EXPECT_EQ(measured[index(kPerson.x0, kPerson.y0)], DepthBackgroundModel::kUnknown);
  // Seen empty once, unmasked: foreground; a reset forgets that too.
  DepthBackgroundModel empty(kW, kH);
  empty.update(spoil_all(wall()));
  EXPECT_EQ(foreground(empty, wall())[index(0, 0)], DepthBackgroundModel::kForeground);
  empty.reset();
  EXPECT_EQ(foreground(empty, wall())[index(0, 0)], DepthBackgroundModel::kUnknown);
}

TEST(TofBackground, CloserOnlyIgnoresDepthsBehindTheBackground) {
  const Region block{40, 60, 16, 16};
  auto farther = wall();
  paint(farther, block, kNaN, 0.5f);
  auto nearer = wall();
  paint(nearer, block, kNaN, -0.5f);
  for (const bool closer_only : {true, false}) {
    BackgroundConfig config;
    config.closer_only = closer_only;
    DepthBackgroundModel m(kW, kH, config);
    Noise noise(0.01f);
    for (int t = 0; t < 50; ++t) m.update(noise(wall()));
    const auto far_fg = count(foreground(m, farther), block);
    EXPECT_EQ(far_fg.inside, closer_only ? 0U : block.size()) << closer_only;
    EXPECT_EQ(far_fg.outside, 0U);
    EXPECT_EQ(count(foreground(m, nearer), block).inside, block.size()) << closer_only;
  }
}

TEST(TofBackground, ResetForgetsEverything) {
  DepthBackgroundModel m(kW, kH);
  for (int t = 0; t < 5; ++t) m.update(wall());
  m.reset();
  EXPECT_EQ(m.updates(1, 1), 0U);
  EXPECT_EQ(m.components(1, 1), 0);
  EXPECT_EQ(m.stats().updates, 0U);
  EXPECT_EQ(m.stats().updated_samples, 0U);
  EXPECT_EQ(total(foreground(m, wall())), kN);
  m.update(wall());  // fast start again
  EXPECT_FLOAT_EQ(m.component(1, 1, 0).weight, 1.0f);
}

std::string message_of(const BackgroundConfig& config, int w = kW, int h = kH) {
  try {
    const DepthBackgroundModel m(w, h, config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(TofBackground, BadConfigsAreRefusedByName) {
  EXPECT_TRUE(BackgroundConfig{}.problems().empty());
  struct Case {
    const char* field;
    void (*spoil)(BackgroundConfig&);
  };
  const Case cases[] = {
      {"max_components", [](BackgroundConfig& c) { c.max_components = 0; }},
      {"max_components", [](BackgroundConfig& c) { c.max_components = 17; }},
      {"history", [](BackgroundConfig& c) { c.history = 0.5; }},
      {"history", [](BackgroundConfig& c) { c.history = std::nan(""); }},
      {"match_sigmas", [](BackgroundConfig& c) { c.match_sigmas = 0; }},
      {"background_sigmas", [](BackgroundConfig& c) { c.background_sigmas = -1; }},
      {"background_ratio", [](BackgroundConfig& c) { c.background_ratio = 0; }},
      {"background_ratio", [](BackgroundConfig& c) { c.background_ratio = 1.1; }},
      {"complexity_prior", [](BackgroundConfig& c) { c.complexity_prior = -0.1; }},
      {"complexity_prior", [](BackgroundConfig& c) { c.complexity_prior = 1; }},
      {"initial_sigma_m", [](BackgroundConfig& c) { c.initial_sigma_m = 0.6; }},
      {"min_sigma_m", [](BackgroundConfig& c) { c.min_sigma_m = 0; }},
      {"min_sigma_m", [](BackgroundConfig& c) { c.min_sigma_m = 0.6; }},
      {"max_sigma_m",
       [](BackgroundConfig& c) { c.max_sigma_m = std::numeric_limits<double>::infinity(); }},
  };
  for (const auto& c : cases) {
    BackgroundConfig config;
    c.spoil(config);
    const auto problems = config.problems();
    ASSERT_FALSE(problems.empty()) << c.field;
    EXPECT_NE(problems.front().find(c.field), std::string::npos) << problems.front();
    const std::string message = message_of(config);
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << ": " << message;
  }
  EXPECT_NE(message_of({}, 0, kH).find("width"), std::string::npos);
  EXPECT_NE(message_of({}, kW, -3).find("-3"), std::string::npos);
}

TEST(TofBackground, SizeMismatchesNameBothSizes) {
  DepthBackgroundModel m(kW, kH);
  const std::vector<float> small(100, 3.0f);
  const auto frame = wall();
  const std::vector<std::uint8_t> short_mask(5, 0);
  std::vector<std::uint8_t> out(kN - 1);
  const auto what = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  const std::string depth = what([&] { m.update(small); });
  EXPECT_NE(depth.find("depth"), std::string::npos) << depth;
  EXPECT_NE(depth.find("100"), std::string::npos) << depth;
  EXPECT_NE(depth.find("19200"), std::string::npos) << depth;
  const std::string mask = what([&] { m.update(frame, short_mask); });
  EXPECT_NE(mask.find("exclude"), std::string::npos) << mask;
  EXPECT_NE(mask.find(" 5 "), std::string::npos) << mask;
  const std::string fg = what([&] { m.foreground(frame, out); });
  EXPECT_NE(fg.find("19199"), std::string::npos) << fg;
  const std::string fg_depth = what([&] { m.foreground(small, out); });
  EXPECT_NE(fg_depth.find("100"), std::string::npos) << fg_depth;
  // A refused call changes nothing.
  EXPECT_EQ(m.stats().updates, 0U);
  EXPECT_EQ(m.updates(0, 0), 0U);
  EXPECT_THROW((void)m.updates(kW, 0), std::out_of_range);
  EXPECT_THROW((void)m.component(0, 0, 0), std::out_of_range);
}

// A log line, not an assertion: the target is update < 0.5 ms and foreground < 0.2 ms per
// 160 x 120 frame in Release on one core.
TEST(TofBackground, TimingLog) {
  DepthBackgroundModel m(kW, kH);
  Noise noise(0.01f);
  std::vector<std::vector<float>> frames;
  frames.reserve(8);
  auto person = wall();
  paint(person, kPerson, kNaN, -0.8f);
  for (int i = 0; i < 8; ++i) frames.push_back(noise(i % 2 == 0 ? wall() : person));
  const auto mask = mask_of(kPerson);
  for (int t = 0; t < 50; ++t) m.update(frames[t % frames.size()]);
  constexpr int kRuns = 400;
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  for (int t = 0; t < kRuns; ++t) m.update(frames[t % frames.size()], mask);
  const double update_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - start).count() / kRuns;
  std::vector<std::uint8_t> out(kN);
  std::size_t sum = 0;
  start = Clock::now();
  for (int t = 0; t < kRuns; ++t) {
    m.foreground(frames[t % frames.size()], out);
    sum += out[index(80, 60)];
  }
  const double fg_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - start).count() / kRuns;
  std::printf("160x120: update %.3f ms, foreground %.3f ms per frame (%zu)\n", update_ms, fg_ms,
              sum);
}

}  // namespace
}  // namespace ptg::tof
