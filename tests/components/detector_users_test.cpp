// detector.users' core on synthetic depth frames rendered here: a camera 2.5 m above the floor
// tilted 30 degrees down, a back wall, people as vertical elliptic cylinders with a head sphere,
// a static cabinet, depth noise growing with z^2 and NaN holes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>

#include "components/detector/core/user_segmentation.hpp"

namespace ptg::detection {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Person {
  double x = 0;  // world, m: the body's vertical axis
  double y = 0;
  double height = 1.75;
  // A slim person in scrubs: 40 cm across the shoulders (world x), 20 cm chest to back (world y).
  // The depth matters for the tests' 0.1 m tolerance on the floor centroid: a camera sees only
  // the front, which pulls the centroid towards it by about 0.7 * half_depth.
  double half_width = 0.20;
  double half_depth = 0.10;
  double head_radius = 0.11;
};

struct Box {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

struct Scene {
  std::vector<Person> people;
  std::vector<Box> boxes;
  double wall_y = 6.0;
  // Flying pixels: at depth edges where the background lies behind a person, this many pixels
  // beyond the edge get depths stepping from the person's towards the background's.
  int flying_pixels = 0;
};

struct Camera {
  int width = 640;
  int height = 480;
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  Eigen::Matrix3d rotation;  // camera -> world: columns are right, down, forward
  Eigen::Vector3d position{0, 0, 2.5};

  explicit Camera(int w = 640, int h = 480) : width(w), height(h) {
    const double s = w / 640.0;
    fx = fy = 525 * s;
    cx = (w - 1) / 2.0;
    cy = (h - 1) / 2.0;
    const double tilt = 30 * kPi / 180;
    const Eigen::Vector3d forward(0, std::cos(tilt), -std::sin(tilt));
    const Eigen::Vector3d right(1, 0, 0);
    rotation.col(0) = right;
    rotation.col(1) = forward.cross(right);  // down
    rotation.col(2) = forward;
  }

  GroundPlane floor() const {
    GroundPlane g;
    g.normal = rotation.transpose() * Eigen::Vector3d::UnitZ();
    g.d = position.z();
    return g;
  }
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const {
    return rotation.transpose() * (world - position);
  }
  Eigen::Vector3d to_world(const Eigen::Vector3d& cam) const { return rotation * cam + position; }
};

// Nearest positive ray parameter of the person (body cylinder with its top cap, head sphere).
std::optional<double> hit_person(const Person& p, const Eigen::Vector3d& o,
                                 const Eigen::Vector3d& d) {
  std::optional<double> best;
  const auto take = [&](double s) {
    if (s > 1e-6 && (!best || s < *best)) best = s;
  };
  const double top = p.height - 0.2;
  const double ox = (o.x() - p.x) / p.half_width, oy = (o.y() - p.y) / p.half_depth;
  const double dx = d.x() / p.half_width, dy = d.y() / p.half_depth;
  const double a = dx * dx + dy * dy, b = 2 * (ox * dx + oy * dy), c = ox * ox + oy * oy - 1;
  const double disc = b * b - 4 * a * c;
  if (a > 0 && disc >= 0) {
    const double s = (-b - std::sqrt(disc)) / (2 * a);
    const double z = o.z() + s * d.z();
    if (z >= 0 && z <= top) take(s);
  }
  if (d.z() < 0) {  // the shoulders' cap
    const double s = (top - o.z()) / d.z();
    const double hx = (o.x() + s * d.x() - p.x) / p.half_width;
    const double hy = (o.y() + s * d.y() - p.y) / p.half_depth;
    if (hx * hx + hy * hy <= 1) take(s);
  }
  const Eigen::Vector3d centre(p.x, p.y, p.height - p.head_radius);
  const Eigen::Vector3d oc = o - centre;
  const double hb = oc.dot(d), hc = oc.squaredNorm() - p.head_radius * p.head_radius;
  const double hd = hb * hb - d.squaredNorm() * hc;
  if (hd >= 0) take((-hb - std::sqrt(hd)) / d.squaredNorm());
  return best;
}

std::optional<double> hit_box(const Box& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = -1e9, t1 = 1e9;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < box.lo[k] || o[k] > box.hi[k]) return std::nullopt;
      continue;
    }
    double a = (box.lo[k] - o[k]) / d[k], b = (box.hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 0) return std::nullopt;
  return t0;
}

struct Render {
  DepthFrame frame;
  std::vector<std::uint8_t> is_person;  // per pixel
};

// Depth is the ray parameter for the direction ((u - cx) / fx, (v - cy) / fy, 1).
Render render(const Scene& scene, const Camera& cam, std::mt19937& rng, bool noise = true,
              bool holes = true) {
  Render r;
  DepthFrame& f = r.frame;
  f.width = cam.width;
  f.height = cam.height;
  f.fx = cam.fx;
  f.fy = cam.fy;
  f.cx = cam.cx;
  f.cy = cam.cy;
  f.metres.assign(static_cast<std::size_t>(cam.width) * cam.height, kNaN);
  r.is_person.assign(f.metres.size(), 0);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uni(0, 1);
  const Eigen::Vector3d& o = cam.position;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dc((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const Eigen::Vector3d d = cam.rotation * dc;
      double best = std::numeric_limits<double>::infinity();
      bool person = false;
      if (d.z() < 0) best = std::min(best, -o.z() / d.z());
      if (d.y() > 0) best = std::min(best, (scene.wall_y - o.y()) / d.y());
      for (const auto& b : scene.boxes) {
        if (auto s = hit_box(b, o, d); s && *s < best) best = *s;
      }
      for (const auto& p : scene.people) {
        if (auto s = hit_person(p, o, d); s && *s < best) {
          best = *s;
          person = true;
        }
      }
      if (!std::isfinite(best)) continue;
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      double z = best;
      if (noise) z += gauss(rng) * (0.001 + 0.0014 * z * z);
      f.metres[i] = static_cast<float>(z);
      r.is_person[i] = person ? 1 : 0;
      if (holes && uni(rng) < 0.01) f.metres[i] = kNaN;
    }
  }
  if (holes) {  // a dark patch on the wall that never returns a depth
    for (int v = cam.height / 24; v < cam.height / 8; ++v) {
      for (int u = cam.width * 3 / 4; u < cam.width * 7 / 8; ++u) {
        f.metres[static_cast<std::size_t>(v) * cam.width + u] = kNaN;
      }
    }
  }
  if (scene.flying_pixels > 0) {
    // Right-hand edges of people: the pixels after the edge get depths between the person's
    // and the background's (what a Kinect shows at depth edges while people move).
    const auto original = f.metres;
    const int n = scene.flying_pixels;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 1; u + n < cam.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
        if (!(r.is_person[i - 1] && !r.is_person[i])) continue;
        const float front = original[i - 1], back = original[i + n];
        if (!(std::isfinite(front) && std::isfinite(back)) || back - front < 0.5F) continue;
        for (int j = 0; j < n; ++j) {
          // Steps of 0.1 m: small enough to stay joined to the person's component.
          f.metres[i + j] = front + 0.1F * static_cast<float>(j + 1);
        }
      }
    }
  }
  return r;
}

// A configuration that learns fast enough for short tests.
UserConfig test_config() {
  UserConfig c;
  c.learning_frames = 15;
  c.stable_frames = 8;
  return c;
}

// The floor point below a person, in the camera frame.
Eigen::Vector3d truth_bottom(const Person& p, const Camera& cam) {
  return cam.to_camera(Eigen::Vector3d(p.x, p.y, 0));
}

// The detection closest to the truth, and its distance on the floor.
double nearest_bottom(const UserFrameResult& r, const Eigen::Vector3d& truth) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& d : r.detections) best = std::min(best, (d.bottom - truth).norm());
  return best;
}

void learn_empty(UserSegmenter& seg, const Scene& empty, const Camera& cam, std::mt19937& rng,
                 int frames) {
  for (int i = 0; i < frames; ++i) seg.segment(render(empty, cam, rng).frame);
}

TEST(UserConfigTest, DefaultsAreConsistentAndBadFieldsAreNamed) {
  EXPECT_TRUE(UserConfig{}.problems().empty());
  UserConfig c;
  c.learning_frames = 5;
  c.stable_frames = 10;
  c.noise_base_m = 0;
  c.voxel_m = -1;
  c.sor_alpha = std::numeric_limits<double>::quiet_NaN();
  c.max_users = 0;
  const auto p = c.problems();
  EXPECT_EQ(p.size(), 5U);
  EXPECT_THROW(UserSegmenter(c, Camera().floor()), std::invalid_argument);
  GroundPlane bad;
  bad.normal = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(UserSegmenter(UserConfig{}, bad), std::invalid_argument);
}

TEST(UserSegmenterTest, BackgroundIsLearntWhilePeopleWalkAndTheyAreFoundOnTheFloor) {
  const Camera cam(320, 240);
  std::mt19937 rng(1);
  UserConfig config = test_config();
  UserSegmenter seg(config, cam.floor());
  // Three people in view from the first frame, swinging sideways (in phase, so that they never
  // overlap in the image) with a period of 4 s at 30 Hz: every background pixel is uncovered for
  // long stretches. A cabinet stands still in the room the whole time.
  const auto scene_at = [](int frame) {
    const double s = std::sin(2 * kPi * frame / 120.0);
    Scene scene;
    scene.people = {
        {-0.9 + 0.4 * s, 3.0, 1.80}, {0.0 + 0.3 * s, 4.6, 1.65}, {0.9 + 0.4 * s, 3.6, 1.90}};
    scene.boxes = {{{2.2, 5.0, 0.0}, {2.7, 5.5, 1.8}}};
    return scene;
  };
  int frames_with_three = 0;
  double worst = 0;
  for (int frame = 0; frame < 160; ++frame) {
    const Scene scene = scene_at(frame);
    const auto result = seg.segment(render(scene, cam, rng).frame);
    EXPECT_EQ(result.background_ready, frame >= config.learning_frames);
    if (frame < 130) continue;
    // By now every pixel's background has been seen: exactly the three people, no ghosts where
    // they stood, nothing for the cabinet.
    ASSERT_EQ(result.detections.size(), 3U) << "frame " << frame;
    ASSERT_EQ(result.clouds.size(), 3U);
    ++frames_with_three;
    for (const auto& p : scene.people) {
      const double e = nearest_bottom(result, truth_bottom(p, cam));
      worst = std::max(worst, e);
      // The visible front surface biases the centroid towards the camera (about 7 cm here);
      // seed 001 section 2.6.5 discusses the same bias.
      EXPECT_LT(e, 0.1) << "frame " << frame;
    }
    for (std::size_t i = 0; i < result.detections.size(); ++i) {
      const auto& d = result.detections[i];
      EXPECT_GT(d.height_m, 1.5);
      EXPECT_LT(d.height_m, 2.0);
      EXPECT_NEAR(cam.floor().signed_height(d.bottom), 0.0, 1e-9);
      EXPECT_FALSE(result.clouds[i].empty());
      EXPECT_GT(d.width_m, 0.2);
      EXPECT_LT(d.width_m, 0.8);
    }
  }
  EXPECT_EQ(frames_with_three, 30);
  std::printf("walking: worst floor-centroid error %.3f m\n", worst);
  EXPECT_EQ(seg.stats().learning_frames, static_cast<std::uint64_t>(config.learning_frames));
  EXPECT_GT(seg.stats().invalid_pixels, 0U);
}

TEST(UserSegmenterTest, TwoPeopleEightyCentimetresApartAreTwoUsers) {
  const Camera cam;  // 640 x 480
  std::mt19937 rng(2);
  UserSegmenter seg(test_config(), cam.floor());
  learn_empty(seg, Scene{}, cam, rng, 15);
  Scene scene;
  scene.people = {{-0.4, 3.5, 1.75}, {0.4, 3.5, 1.70}};
  const auto result = seg.segment(render(scene, cam, rng).frame);
  ASSERT_EQ(result.detections.size(), 2U);
  for (const auto& p : scene.people) EXPECT_LT(nearest_bottom(result, truth_bottom(p, cam)), 0.1);
  // One behind the other, 0.8 m further, partly hidden: still two users (depth continuity).
  Scene behind;
  behind.people = {{-0.1, 3.0, 1.75}, {0.25, 3.8, 1.85}};
  const auto r2 = seg.segment(render(behind, cam, rng).frame);
  EXPECT_EQ(r2.detections.size(), 2U);
}

TEST(UserSegmenterTest, AStaticPersonHighObjectFromTheFirstFrameIsBackground) {
  const Camera cam(320, 240);
  std::mt19937 rng(3);
  UserSegmenter seg(test_config(), cam.floor());
  Scene scene;
  scene.people = {{0.8, 4.0, 1.80}};  // a mannequin: never moves
  scene.boxes = {{{-1.2, 4.0, 0.0}, {-0.7, 4.5, 1.9}}};
  for (int i = 0; i < 40; ++i) {
    const auto r = seg.segment(render(scene, cam, rng).frame);
    if (i >= 15) {
      EXPECT_TRUE(r.detections.empty()) << "frame " << i;
    }
  }
  // Someone walks in: only they are a user.
  Scene with_person = scene;
  with_person.people.push_back({-0.1, 3.0, 1.7});
  const auto r = seg.segment(render(with_person, cam, rng).frame);
  ASSERT_EQ(r.detections.size(), 1U);
  EXPECT_LT(nearest_bottom(r, truth_bottom(with_person.people.back(), cam)), 0.1);
}

TEST(UserSegmenterTest, SmallAndShortThingsAreNotUsers) {
  const Camera cam(320, 240);
  std::mt19937 rng(4);
  UserSegmenter seg(test_config(), cam.floor());
  learn_empty(seg, Scene{}, cam, rng, 15);
  Scene scene;
  scene.boxes = {{{-1.0, 3.0, 0.0}, {-0.4, 3.6, 0.8}},    // a low table: too short
                 {{0.8, 3.5, 1.2}, {0.84, 3.54, 1.24}}};  // a 4 cm cube in the air: too small
  const auto r = seg.segment(render(scene, cam, rng).frame);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_GE(seg.stats().components_short, 1U);
  EXPECT_GE(seg.stats().components_small, 1U);
}

// Points further than 0.1 m from the rendered person's surface, in the world frame.
std::size_t points_off_the_body(const std::vector<Eigen::Vector3f>& cloud, const Person& p,
                                const Camera& cam) {
  std::size_t off = 0;
  for (const auto& q : cloud) {
    const Eigen::Vector3d w = cam.to_world(q.cast<double>());
    const double ex = (w.x() - p.x) / (p.half_width + 0.1);
    const double ey = (w.y() - p.y) / (p.half_depth + 0.1);
    const bool body = ex * ex + ey * ey <= 1 && w.z() <= p.height - 0.1;
    const bool head =
        (w - Eigen::Vector3d(p.x, p.y, p.height - p.head_radius)).norm() <= p.head_radius + 0.1;
    off += body || head ? 0 : 1;
  }
  return off;
}

TEST(UserSegmenterTest, OutlierRemovalTakesFlyingPixelsOffTheEdges) {
  const Camera cam;
  Scene scene;
  scene.people = {{0.2, 3.2, 1.8}};
  scene.flying_pixels = 5;  // a trail 0.1 - 0.5 m behind each right-hand edge pixel

  const auto run = [&](int sor_k, std::size_t& cloud_size, std::uint64_t& removed) {
    std::mt19937 rng(5);
    UserConfig c = test_config();
    c.sor_k = sor_k;
    UserSegmenter seg(c, cam.floor());
    learn_empty(seg, Scene{}, cam, rng, 15);
    const auto r = seg.segment(render(scene, cam, rng).frame);
    EXPECT_EQ(r.detections.size(), 1U);
    if (r.clouds.empty()) return std::size_t{0};
    cloud_size = r.clouds[0].size();
    removed = seg.stats().outliers_removed;
    return points_off_the_body(r.clouds[0], scene.people[0], cam);
  };
  std::size_t size_raw = 0, size_sor = 0;
  std::uint64_t removed_raw = 0, removed_sor = 0;
  const std::size_t off_raw = run(0, size_raw, removed_raw);
  const std::size_t off_sor = run(50, size_sor, removed_sor);
  std::printf("flying pixels: %zu of %zu points off the body without SOR, %zu of %zu with\n",
              off_raw, size_raw, off_sor, size_sor);
  // The trail joins the person's component (steps below the depth-continuity threshold) and
  // survives the 2 x 2 erosion on the right-hand side: without SOR it is in the cloud.
  EXPECT_GT(off_raw, 20U);
  EXPECT_EQ(removed_raw, 0U);
  EXPECT_GT(removed_sor, 0U);
  EXPECT_LE(off_sor * 10, off_raw);
  EXPECT_LE(off_sor, size_sor / 50);
}

TEST(UserSegmenterTest, BadFramesAreCountedAndNeverCrash) {
  const Camera cam(160, 120);
  std::mt19937 rng(6);
  UserSegmenter seg(test_config(), cam.floor());
  learn_empty(seg, Scene{}, cam, rng, 15);
  Scene scene;
  scene.people = {{0.0, 3.2, 1.8}};
  const DepthFrame good = render(scene, cam, rng).frame;

  DepthFrame mismatch = good;
  mismatch.metres.pop_back();
  DepthFrame no_fx = good;
  no_fx.fx = 0;
  DepthFrame nan_fy = good;
  nan_fy.fy = std::numeric_limits<double>::quiet_NaN();
  DepthFrame inf_cx = good;
  inf_cx.cx = std::numeric_limits<double>::infinity();
  DepthFrame empty;
  DepthFrame negative = good;
  negative.width = -160;
  negative.height = -120;
  for (const DepthFrame* f : {&mismatch, &no_fx, &nan_fy, &inf_cx, &empty, &negative}) {
    const auto r = seg.segment(*f);
    EXPECT_TRUE(r.detections.empty());
    EXPECT_TRUE(r.clouds.empty());
    EXPECT_FALSE(r.background_ready);
  }
  EXPECT_EQ(seg.stats().bad_frames, 6U);

  // A frame with no depth at all, and one of zeros and negatives: no users, pixels counted.
  DepthFrame all_nan = good;
  std::fill(all_nan.metres.begin(), all_nan.metres.end(), kNaN);
  const std::uint64_t invalid_before = seg.stats().invalid_pixels;
  EXPECT_TRUE(seg.segment(all_nan).detections.empty());
  EXPECT_EQ(seg.stats().invalid_pixels - invalid_before, all_nan.metres.size());
  DepthFrame zeros = good;
  for (std::size_t i = 0; i < zeros.metres.size(); ++i) zeros.metres[i] = i % 2 ? 0.0F : -1.0F;
  EXPECT_TRUE(seg.segment(zeros).detections.empty());

  // The model survived: the good frame still gives its person.
  EXPECT_EQ(seg.segment(good).detections.size(), 1U);
  EXPECT_EQ(seg.stats().bad_frames, 6U);
  EXPECT_EQ(seg.stats().model_resets, 0U);

  // A new resolution relearns the background from scratch.
  const Camera other(320, 240);
  const auto r = seg.segment(render(scene, other, rng).frame);
  EXPECT_FALSE(r.background_ready);
  EXPECT_EQ(seg.stats().model_resets, 1U);
}

TEST(UserSegmenterTest, ReusedResultAndTimingOnVga) {
  const Camera cam;
  Scene scene;
  scene.people = {{-1.0, 3.0, 1.8}, {0.1, 4.2, 1.7}, {1.1, 3.4, 1.85}};
  // The defaults, then without SOR, to show where the time goes (printed, never asserted).
  for (const int sor_k : {50, 0}) {
    std::mt19937 rng(7);
    UserConfig config;
    config.sor_k = sor_k;
    UserSegmenter seg(config, cam.floor());
    learn_empty(seg, Scene{}, cam, rng, config.learning_frames);
    std::vector<DepthFrame> frames;
    for (int i = 0; i < 5; ++i) frames.push_back(render(scene, cam, rng).frame);
    UserFrameResult result;
    const int runs = 20;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < runs; ++i) {
      seg.segment(frames[i % frames.size()], result);
      ASSERT_EQ(result.detections.size(), 3U);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        runs;
    std::size_t points = 0;
    for (const auto& c : result.clouds) points += c.size();
    std::printf("segment(): %.2f ms per 640x480 frame with 3 people, sor_k %d (%zu points)\n", ms,
                sor_k, points);
    for (const auto& p : scene.people) {
      EXPECT_LT(nearest_bottom(result, truth_bottom(p, cam)), 0.1);
    }
  }
}

}  // namespace
}  // namespace ptg::detection
