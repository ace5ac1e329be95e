// The top-view head detector (seed 003 sections 2.4.1-2.4.2) on depth images ray-cast here:
// people (an ellipsoid head on ellipsoid shoulders and torso) under a camera 2.8 m above the
// floor, tables, a child, holes; the fast morphology against the seed's straightforward one;
// bad frames; the Kinect disparity linearisation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "components/detector/core/topview_heads.hpp"

namespace ptg::detection {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// A small ray caster. World: z up, the floor z = 0. The camera at (0, 0, height) looks down,
// tilted by `tilt_deg` from the vertical towards +y; columns of r are its x, y, z axes.

struct Camera {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  int w = 320, h = 240;
  double f = 0, cx = 0, cy = 0;

  Eigen::Vector3d to_world(const Eigen::Vector3d& p) const { return r * p + t; }
  GroundPlane floor() const { return {r.transpose() * Eigen::Vector3d::UnitZ(), t.z()}; }
};

Camera ceiling(double height, double tilt_deg, int w, int h) {
  const double s = std::sin(tilt_deg * kDeg), c = std::cos(tilt_deg * kDeg);
  const Eigen::Vector3d z(0, s, -c), x(1, 0, 0);
  Camera cam;
  cam.r.col(0) = x;
  cam.r.col(1) = z.cross(x);
  cam.r.col(2) = z;
  cam.t = {0, 0, height};
  cam.w = w;
  cam.h = h;
  cam.f = (w / 2.0) / std::tan(58.5 / 2 * kDeg);  // Kinect v1: 571.3 px at 640, 285.6 at 320
  cam.cx = (w - 1) / 2.0;
  cam.cy = (h - 1) / 2.0;
  return cam;
}

struct Ellipsoid {
  Eigen::Vector3d centre;
  Eigen::Vector3d axes;  // semi-axes along the person's lateral, frontal and vertical directions
  double yaw = 0;        // rad, about z
};

struct Box {
  Eigen::Vector3d min, max;
};

struct Person {
  Eigen::Vector2d xy;
  double height = 1.75;
  double yaw = 0;  // rad: 0 = shoulders along x
};

struct Scene {
  std::vector<Ellipsoid> ellipsoids;
  std::vector<Box> boxes;

  void add(const Person& p) {
    const Eigen::Vector3d at(p.xy.x(), p.xy.y(), 0);
    const double hh = p.height;
    ellipsoids.push_back({at + Eigen::Vector3d(0, 0, hh - 0.12), {0.08, 0.10, 0.12}, p.yaw});
    ellipsoids.push_back({at + Eigen::Vector3d(0, 0, hh - 0.32), {0.23, 0.12, 0.09}, p.yaw});
    const double torso = (hh - 0.32) / 2;
    ellipsoids.push_back({at + Eigen::Vector3d(0, 0, torso), {0.17, 0.11, torso + 0.02}, p.yaw});
  }
};

double hit(const Ellipsoid& e, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(-e.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d oo = (rot * (o - e.centre)).cwiseQuotient(e.axes);
  const Eigen::Vector3d dd = (rot * d).cwiseQuotient(e.axes);
  const double a = dd.squaredNorm(), b = oo.dot(dd), c = oo.squaredNorm() - 1;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double s = (-b - std::sqrt(disc)) / a;
  return s > 0 ? s : kInf;
}

double hit(const Box& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double lo = 0, hi = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (o[i] < box.min[i] || o[i] > box.max[i]) return kInf;
      continue;
    }
    double a = (box.min[i] - o[i]) / d[i], b = (box.max[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return lo <= hi && lo > 0 ? lo : kInf;
}

DepthFrame render(const Camera& cam, const Scene& scene, double noise_m = 0.0,
                  std::uint32_t seed = 1) {
  DepthFrame frame;
  frame.width = cam.w;
  frame.height = cam.h;
  frame.fx = frame.fy = cam.f;
  frame.cx = cam.cx;
  frame.cy = cam.cy;
  frame.metres.resize(static_cast<std::size_t>(cam.w * cam.h));
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, noise_m > 0 ? noise_m : 1);
  for (int v = 0; v < cam.h; ++v) {
    for (int u = 0; u < cam.w; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.f, (v - cam.cy) / cam.f, 1);
      const Eigen::Vector3d d = cam.r * ray;  // the parameter along d is the depth z
      double s = d.z() < 0 ? -cam.t.z() / d.z() : kInf;
      for (const auto& e : scene.ellipsoids) s = std::min(s, hit(e, cam.t, d));
      for (const auto& b : scene.boxes) s = std::min(s, hit(b, cam.t, d));
      if (noise_m > 0) s += gauss(rng);
      frame.metres[static_cast<std::size_t>(v * cam.w + u)] =
          std::isfinite(s) ? static_cast<float>(s) : kNaNf;
    }
  }
  return frame;
}

// Holes: a disc of NaN pixels around the image of each point, and a fraction of random pixels.
void punch_holes(const Camera& cam, const std::vector<Eigen::Vector3d>& at_world, int radius_px,
                 double fraction, DepthFrame& frame) {
  for (const auto& pw : at_world) {
    const Eigen::Vector3d pc = cam.r.transpose() * (pw - cam.t);
    const double u0 = cam.f * pc.x() / pc.z() + cam.cx, v0 = cam.f * pc.y() / pc.z() + cam.cy;
    for (int v = 0; v < cam.h; ++v) {
      for (int u = 0; u < cam.w; ++u) {
        if ((u - u0) * (u - u0) + (v - v0) * (v - v0) <= radius_px * radius_px) {
          frame.metres[static_cast<std::size_t>(v * cam.w + u)] = kNaNf;
        }
      }
    }
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (auto& z : frame.metres) {
    if (uniform(rng) < fraction) z = (uniform(rng) < 0.5) ? kNaNf : 0.0f;
  }
}

// Each person matched by exactly one detection whose floor point lies within tol_m of the floor
// point below the head's centre, with the right height; no other detections.
void expect_people(const Camera& cam, const std::vector<Person>& people,
                   const std::vector<PersonDetection>& dets, double tol_m = 0.05) {
  ASSERT_EQ(dets.size(), people.size());
  std::vector<bool> used(dets.size(), false);
  for (const auto& p : people) {
    int best = -1;
    double best_d = kInf;
    for (std::size_t i = 0; i < dets.size(); ++i) {
      const Eigen::Vector3d b = cam.to_world(dets[i].bottom);
      const double dist = (b.head<2>() - p.xy).norm();
      if (!used[i] && dist < best_d) {
        best_d = dist;
        best = static_cast<int>(i);
      }
    }
    ASSERT_GE(best, 0);
    used[static_cast<std::size_t>(best)] = true;
    const PersonDetection& d = dets[static_cast<std::size_t>(best)];
    EXPECT_LT(best_d, tol_m) << "person at " << p.xy.transpose() << " h " << p.height;
    EXPECT_NEAR(d.height_m, p.height, 0.02);
    EXPECT_NEAR(cam.to_world(d.top).z(), d.height_m, 1e-6);
    EXPECT_NEAR(cam.to_world(d.bottom).z(), 0.0, 1e-6);
    EXPECT_GT(cam.to_world(d.centroid).z(), p.height - 0.15) << "the centroid is on the head";
    EXPECT_GT(d.width_m, 0.10);
    EXPECT_LT(d.width_m, 0.30);
    EXPECT_GT(d.confidence, 0.5);
    EXPECT_LE(d.confidence, 1.0);
    EXPECT_NEAR(d.distance_m, d.centroid.norm(), 1e-12);
  }
}

void expect_same(const std::vector<PersonDetection>& a, const std::vector<PersonDetection>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centroid, b[i].centroid);
    EXPECT_EQ(a[i].top, b[i].top);
    EXPECT_EQ(a[i].bottom, b[i].bottom);
    EXPECT_EQ(a[i].height_m, b[i].height_m);
    EXPECT_EQ(a[i].width_m, b[i].width_m);
    EXPECT_EQ(a[i].confidence, b[i].confidence);
  }
}

std::vector<PersonDetection> detect_both(const Camera& cam, const DepthFrame& frame,
                                         const TopviewConfig& config = {}) {
  TopviewHeadDetector fast(config, cam.floor());
  TopviewHeadDetector slow(config, cam.floor());
  const auto a = fast.detect(frame);
  std::vector<PersonDetection> b;
  slow.detect_reference(frame, b);
  expect_same(a, b);
  EXPECT_EQ(fast.stats().filled_pixels, slow.stats().filled_pixels);
  EXPECT_EQ(fast.stats().regions, slow.stats().regions);
  EXPECT_EQ(fast.height_image(), slow.height_image());
  EXPECT_EQ(fast.hmaxima_image(), slow.hmaxima_image());
  return a;
}

// ---------------------------------------------------------------------------------------------

TEST(TopviewHeads, FourPeopleOfDifferentHeights) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  const std::vector<Person> people{{{-0.30, -0.20}, 1.55, 0.3},
                                   {{0.30, -0.20}, 1.70, 1.2},
                                   {{-0.30, 0.20}, 1.85, 0.0},
                                   {{0.30, 0.20}, 1.95, 2.0}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  const auto dets = detect_both(cam, render(cam, scene, 0.003));
  expect_people(cam, people, dets);
}

TEST(TopviewHeads, TwoPeopleShoulderToShoulderAreTwo) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  const std::vector<Person> people{{{-0.25, 0.0}, 1.80, 0.0}, {{0.25, 0.0}, 1.75, 0.0}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  expect_people(cam, people, detect_both(cam, render(cam, scene, 0.003)));
}

TEST(TopviewHeads, AChildAndATableAreIgnored) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  const std::vector<Person> people{{{0.35, 0.1}, 1.72, 0.5}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  scene.add(Person{{-0.3, -0.3}, 0.90, 0.0});                    // a child
  scene.boxes.push_back({{-0.9, 0.2, 0.70}, {0.1, 1.0, 0.75}});  // a table
  TopviewHeadDetector det({}, cam.floor());
  expect_people(cam, people, det.detect(render(cam, scene, 0.003)));
}

TEST(TopviewHeads, AFlatTableGivesNoHead) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  Scene table;
  table.boxes.push_back({{-0.6, -0.4, 0.70}, {0.6, 0.4, 0.75}});
  EXPECT_TRUE(detect_both(cam, render(cam, table, 0.003)).empty());
  // A counter above min_height_m is a regional maximum with a head's aspect, but far too wide.
  Scene counter;
  counter.boxes.push_back({{-0.6, -0.3, 0.0}, {0.6, 0.3, 1.10}});
  TopviewHeadDetector det({}, cam.floor());
  EXPECT_TRUE(det.detect(render(cam, counter, 0.003)).empty());
  EXPECT_EQ(det.stats().rejected_width, 1u);
  // Without the width limit it would be taken for a 1.1 m tall person.
  TopviewConfig no_limit;
  no_limit.max_width_m = 0;
  TopviewHeadDetector open(no_limit, cam.floor());
  EXPECT_EQ(open.detect(render(cam, counter, 0.003)).size(), 1u);
}

TEST(TopviewHeads, HolesOnHeadsAreFilled) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  const std::vector<Person> people{{{-0.25, -0.1}, 1.60, 0.0}, {{0.3, 0.15}, 1.90, 0.7}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  DepthFrame frame = render(cam, scene, 0.003);
  std::vector<Eigen::Vector3d> heads;
  for (const auto& p : people) heads.emplace_back(p.xy.x() + 0.03, p.xy.y(), p.height);
  punch_holes(cam, heads, 7, 0.10, frame);
  TopviewHeadDetector det({}, cam.floor());
  const auto dets = detect_both(cam, frame);
  expect_people(cam, people, dets);
  det.detect(frame);
  EXPECT_GT(det.stats().filled_pixels, 7000u);  // 10% random plus two discs
  for (const float f : det.height_image()) EXPECT_TRUE(std::isfinite(f));
}

TEST(TopviewHeads, ATiltedCamera) {
  const Camera cam = ceiling(2.8, 20, 320, 240);
  // The optical axis meets head level (1 m below the camera) about 0.36 m ahead.
  const std::vector<Person> people{
      {{-0.25, 0.30}, 1.78, 0.0}, {{0.30, 0.45}, 1.65, 1.0}, {{0.0, 0.80}, 1.85, 0.4}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  expect_people(cam, people, detect_both(cam, render(cam, scene, 0.003)));
}

TEST(TopviewHeads, A640x480InputIsSubsampled) {
  const Camera cam = ceiling(2.8, 0, 640, 480);
  const std::vector<Person> people{{{-0.3, 0.1}, 1.68, 0.0}, {{0.25, -0.15}, 1.83, 0.9}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  DepthFrame frame = render(cam, scene, 0.003);
  punch_holes(cam, {}, 0, 0.3, frame);  // 30% holes: blocks keep a valid pixel where they have one
  TopviewHeadDetector det({}, cam.floor());
  const auto dets = det.detect(frame);
  EXPECT_EQ(det.work_width(), 320);
  EXPECT_EQ(det.work_height(), 240);
  expect_people(cam, people, dets);
  // About 0.3^4 of the blocks have no valid pixel at all.
  EXPECT_LT(det.stats().filled_pixels, 320u * 240u / 50u);
  expect_same(dets, detect_both(cam, frame));
}

TEST(TopviewHeads, AnotherWorkSizeScalesTheArea) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  const std::vector<Person> people{{{0.0, 0.0}, 1.75, 0.0}};
  Scene scene;
  for (const auto& p : people) scene.add(p);
  TopviewConfig small;
  small.work_width = 160;
  small.work_height = 120;
  EXPECT_DOUBLE_EQ(small.min_area_for(160, 120), 37.5);
  TopviewHeadDetector det(small, cam.floor());
  const auto dets = det.detect(render(cam, scene));
  EXPECT_EQ(det.work_width(), 160);
  expect_people(cam, people, dets);
}

TEST(TopviewHeads, SmallAndElongatedMaximaAreRejected) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  Scene scene;
  // A 4 cm pole 1.5 m high is too small; a 1 m x 8 cm bar at 1.6 m is too elongated.
  scene.boxes.push_back({{-0.02, -0.02, 0.0}, {0.02, 0.02, 1.5}});
  scene.boxes.push_back({{-0.5, 0.25, 1.5}, {0.5, 0.33, 1.6}});
  scene.boxes.push_back({{-0.05, 0.25, 0.0}, {0.05, 0.33, 1.5}});
  TopviewConfig config;
  config.max_width_m = 0;  // so that the bar is judged by its aspect alone
  TopviewHeadDetector det(config, cam.floor());
  EXPECT_TRUE(det.detect(render(cam, scene)).empty());
  EXPECT_EQ(det.stats().regions, det.stats().rejected_area + det.stats().rejected_aspect);
  EXPECT_GE(det.stats().rejected_aspect, 1u);
}

TEST(TopviewHeads, BadFramesAreCountedNotFatal) {
  const Camera cam = ceiling(2.8, 0, 320, 240);
  Scene scene;
  scene.add(Person{{0, 0}, 1.8, 0});
  const DepthFrame good = render(cam, scene);
  TopviewHeadDetector det({}, cam.floor());
  std::vector<DepthFrame> bad(7, good);
  bad[0].metres.pop_back();
  bad[1].fx = 0;
  bad[2].fy = -1;
  bad[3].cx = std::numeric_limits<double>::quiet_NaN();
  bad[4].width = 0;
  bad[5].height = -240;
  bad[6].metres.clear();
  for (const auto& f : bad) EXPECT_TRUE(det.detect(f).empty());
  EXPECT_EQ(det.stats().frames, 7u);
  EXPECT_EQ(det.stats().invalid_frames, 7u);
  // Valid but empty: all holes, all floor, a tiny frame.
  DepthFrame holes = good;
  std::fill(holes.metres.begin(), holes.metres.end(), kNaNf);
  EXPECT_TRUE(det.detect(holes).empty());
  EXPECT_TRUE(det.detect(render(cam, Scene{})).empty());
  DepthFrame tiny;
  tiny.width = 1;
  tiny.height = 1;
  tiny.metres = {1.0f};
  tiny.fx = tiny.fy = 1;
  det.detect(tiny);  // min_area_px scales down to a fraction of a pixel: whatever it finds
  EXPECT_EQ(det.stats().invalid_frames, 7u);
  // And it still works afterwards.
  EXPECT_EQ(det.detect(good).size(), 1u);
}

TEST(TopviewHeads, ConfigProblemsNameTheField) {
  EXPECT_TRUE(TopviewConfig{}.problems().empty());
  TopviewConfig c;
  c.work_width = 0;
  c.work_height = 8;
  c.h_m = 0;
  c.min_height_m = -1;
  c.max_height_m = std::numeric_limits<double>::quiet_NaN();
  c.min_area_px = 0;
  c.min_aspect = 1.5;
  c.max_width_m = -1;
  const auto p = c.problems();
  ASSERT_EQ(p.size(), 8u);
  const char* fields[] = {"work_width",   "work_height", "h_m",        "min_height_m",
                          "max_height_m", "min_area_px", "min_aspect", "max_width_m"};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NE(p[i].find(fields[i]), std::string::npos) << p[i];
  }
  EXPECT_THROW(TopviewHeadDetector(c, GroundPlane{}), std::invalid_argument);
  const GroundPlane floor{-Eigen::Vector3d::UnitZ(), 2.8};
  EXPECT_NO_THROW(TopviewHeadDetector({}, floor));
  EXPECT_THROW(TopviewHeadDetector({}, GroundPlane{Eigen::Vector3d::UnitZ(), -2.8}),
               std::invalid_argument);  // the camera below the floor
  EXPECT_THROW(TopviewHeadDetector({}, GroundPlane{Eigen::Vector3d::Zero(), 2.8}),
               std::invalid_argument);
  // The normal is normalised.
  TopviewHeadDetector scaled({}, GroundPlane{-2 * Eigen::Vector3d::UnitZ(), 5.6});
  EXPECT_NEAR(scaled.floor().d, 2.8, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The morphology on random images: the fast methods give bit-identical results to the seed's.

TEST(TopviewMorphology, FillMatchesTheIterativeDilations) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(0, 3);
  std::uniform_real_distribution<double> uniform(0, 1);
  topview::Morphology morph;
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 5 + trial * 7, h = 3 + trial * 5;
    const double hole = trial % 4 == 0 ? 0.97 : 0.1 + 0.04 * trial;
    std::vector<float> img(static_cast<std::size_t>(w * h));
    std::vector<std::uint8_t> valid(img.size());
    for (std::size_t p = 0; p < img.size(); ++p) {
      valid[p] = uniform(rng) >= hole;
      img[p] = valid[p] ? value(rng) : kNaNf;
    }
    // A large hole too.
    for (int y = h / 4; y < h / 2; ++y) {
      for (int x = w / 3; x < w; ++x) {
        valid[static_cast<std::size_t>(y * w + x)] = 0;
        img[static_cast<std::size_t>(y * w + x)] = kNaNf;
      }
    }
    auto img2 = img;
    auto valid2 = valid;
    const auto a = morph.fill_invalid(w, h, img, valid);
    const auto b = topview::reference::fill_invalid(w, h, img2, valid2);
    EXPECT_EQ(a, b);
    EXPECT_EQ(img, img2) << "trial " << trial;
    EXPECT_EQ(valid, valid2);
  }
}

TEST(TopviewMorphology, FillTakesTheHighestNeighbourLayerByLayer) {
  // 1 x 5: valid 1 and 3 at the ends, holes between; then one layer at a time from both ends.
  std::vector<float> img{1, kNaNf, kNaNf, kNaNf, 3};
  std::vector<std::uint8_t> valid{1, 0, 0, 0, 1};
  topview::Morphology morph;
  EXPECT_EQ(morph.fill_invalid(5, 1, img, valid), 3u);
  EXPECT_EQ(img, (std::vector<float>{1, 1, 3, 3, 3}));
  // No valid pixel: zeros, still invalid.
  std::vector<float> none(6, kNaNf);
  std::vector<std::uint8_t> invalid(6, 0);
  EXPECT_EQ(morph.fill_invalid(3, 2, none, invalid), 0u);
  EXPECT_EQ(none, std::vector<float>(6, 0.0f));
}

TEST(TopviewMorphology, ReconstructionMatchesTheIterativeGeodesicDilations) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> value(0, 2);
  topview::Morphology morph;
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 4 + trial * 9, h = 2 + trial * 6;
    std::vector<float> mask(static_cast<std::size_t>(w * h));
    // Smooth-ish hills plus noise, so that there are plateaus, saddles and long propagations.
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        mask[static_cast<std::size_t>(y * w + x)] =
            static_cast<float>(1 + std::sin(0.3 * x) * std::cos(0.2 * y)) +
            (trial % 2 ? value(rng) * 0.1f : 0.0f);
      }
    }
    std::vector<float> marker(mask.size());
    for (std::size_t p = 0; p < mask.size(); ++p) marker[p] = std::max(mask[p] - 0.3f, 0.0f);
    auto marker2 = marker;
    morph.reconstruct(w, h, marker, mask);
    topview::reference::reconstruct(w, h, marker2, mask);
    EXPECT_EQ(marker, marker2) << "trial " << trial;
    for (std::size_t p = 0; p < mask.size(); ++p) ASSERT_LE(marker[p], mask[p]);
  }
}

TEST(TopviewMorphology, HMaximaKeepsOnlyDomesHigherThanH) {
  // 1-D profile: a dome of 1.0 over a saddle at 0.5, and a bump of 0.1 over 0.6.
  const std::vector<float> f{0, 0.5f, 1.0f, 0.5f, 0.6f, 0.7f, 0.6f, 0.6f, 0};
  std::vector<float> m(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) m[i] = std::max(f[i] - 0.3f, 0.0f);
  topview::Morphology morph;
  morph.reconstruct(static_cast<int>(f.size()), 1, m, f);
  // The dome is cut to 1.0 - 0.3; the bump (dynamic 0.1 < 0.3) is levelled into its surroundings.
  EXPECT_FLOAT_EQ(m[2], 0.7f);
  EXPECT_FLOAT_EQ(m[5], m[4]);
  EXPECT_FLOAT_EQ(m[4], 0.5f);
}

// ---------------------------------------------------------------------------------------------

TEST(KinectDisparity, TheoreticalModelMatchesTheSeedsTable) {
  // Seed 003 Table 6 (re-aligned, see the header): raw value -> wall distance.
  const std::vector<std::pair<int, double>> table{{741, 1.0}, {842, 1.4},  {917, 2.0}, {958, 2.6},
                                                  {976, 3.0}, {1005, 4.0}, {1014, 4.5}};
  for (const auto& [raw, metres] : table) {
    EXPECT_NEAR(kinect_disparity_to_metres(static_cast<std::uint16_t>(raw)), metres, 0.025 * metres)
        << raw;
    EXPECT_NEAR(kinect_disparity_to_metres_empirical(static_cast<std::uint16_t>(raw)), metres,
                0.03 * metres)
        << raw;
  }
  // The formula itself: 8 * 0.075 * 580 / (1091.8 - raw).
  EXPECT_NEAR(kinect_disparity_to_metres(741), 348.0 / 350.8, 1e-12);
  EXPECT_NEAR(kinect_disparity_to_metres(0), 348.0 / 1091.8, 1e-12);
  EXPECT_LT(kinect_disparity_to_metres(900), kinect_disparity_to_metres(901));
}

TEST(KinectDisparity, InvalidValuesAreNan) {
  EXPECT_TRUE(std::isnan(kinect_disparity_to_metres(2047)));
  EXPECT_TRUE(std::isnan(kinect_disparity_to_metres(4000)));
  EXPECT_TRUE(std::isnan(kinect_disparity_to_metres(1092)));  // at or past the offset
  EXPECT_TRUE(std::isnan(kinect_disparity_to_metres_empirical(2047)));
  EXPECT_TRUE(std::isnan(kinect_disparity_to_metres_empirical(1500)));
  const DepthFrame f =
      depth_frame_from_kinect_disparity(2, 2, {741, 2047, 5000, 1014}, 285, 285, 0.5, 0.5);
  ASSERT_EQ(f.metres.size(), 4u);
  EXPECT_FLOAT_EQ(f.metres[0], static_cast<float>(kinect_disparity_to_metres(741)));
  EXPECT_TRUE(std::isnan(f.metres[1]));
  EXPECT_TRUE(std::isnan(f.metres[2]));
  EXPECT_NEAR(f.metres[3], 348.0 / 77.8, 1e-5);
  EXPECT_EQ(f.width, 2);
  EXPECT_EQ(f.fx, 285);
}

}  // namespace
}  // namespace ptg::detection
