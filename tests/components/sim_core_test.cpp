// The simulator's core: scenario files, motion, ray casting, the device models.
#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <numeric>
#include <tuple>

#include "components/sim/core/camera_sim.hpp"
#include "components/sim/core/preview.hpp"
#include "components/sim/core/scenario.hpp"
#include "components/sim/scenario_file.hpp"

namespace ptg::sim {
namespace {

namespace fs = std::filesystem;

Scenario parse_ok(const std::string& text) {
  files::Diagnostics d;
  auto s = parse_scenario(text, "test.yaml", d);
  EXPECT_FALSE(d.has_errors()) << d.format();
  return s;
}

std::string parse_errors(const std::string& text) {
  files::Diagnostics d;
  (void)parse_scenario(text, "bad.yaml", d);
  EXPECT_TRUE(d.has_errors()) << "expected errors for:\n" << text;
  return d.format();
}

// A 10 x 10 x 3 m room, one camera at (1, 5, 1.5) looking along +x at the far wall 9 m away.
const char* kCorridor = R"(
name: corridor
room: { size: [10, 10, 3] }
cameras:
  cam:
    model: MODEL
    position: [1, 5, 1.5]
    look_at: [9, 5, 1.5]
    max_range_m: 9.5
    noise: NOISE
)";

std::string corridor(const std::string& model, double noise, const std::string& extra = "") {
  std::string s = kCorridor;
  s.replace(s.find("MODEL"), 5, model);
  s.replace(s.find("NOISE"), 5, std::to_string(noise));
  return s + extra;
}

TEST(SimGeometry, APlaneFacingTheCameraHasOneDepthEverywhere) {
  const auto s = parse_ok(corridor("kinect2", 0));
  CameraSimulator sim(s, "cam");
  (void)sim.depth(0);
  const auto& r = sim.last_depth_rendering();
  std::size_t far_wall = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    // The far wall fills the middle of the image: z is 9 m there, whatever the pixel's ray angle.
    const int u = static_cast<int>(i) % r.width, v = static_cast<int>(i) / r.width;
    if (std::abs(u - r.width / 2) < 40 && std::abs(v - r.height / 2) < 30) {
      ASSERT_EQ(r.labels[i], label::kRoom);
      EXPECT_NEAR(r.z[i], 9.0, 1e-4) << u << "," << v;
      ++far_wall;
    }
  }
  EXPECT_GT(far_wall, 4000U);
}

TEST(SimGeometry, AKnownPointProjectsWhereExpectedAtItsDepth) {
  // A small box whose front face centre is at (4.9, 5.3, 1.2): 3.9 m ahead of the camera.
  auto with_box = parse_ok(corridor("kinect2", 0));
  with_box.room.boxes.push_back({"probe", {5.0, 5.3, 1.2}, {0.2, 0.2, 0.2}, 0, {}});
  CameraSimulator sim(with_box, "cam");
  const auto f = sim.depth(0);
  const auto& cam = sim.camera();
  const auto px = sim.depth_view().project({4.9, 5.3, 1.2});
  ASSERT_TRUE(px);
  // Optical frame: x right (= world -y), y down (= world -z): 0.3 m left and 0.3 m down.
  EXPECT_NEAR(px->x(), cam.depth.cx + cam.depth.fx * (-0.3 / 3.9), 1e-6);
  EXPECT_NEAR(px->y(), cam.depth.cy + cam.depth.fy * (0.3 / 3.9), 1e-6);
  const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
  const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.depth.width) +
                 static_cast<std::size_t>(u);
  EXPECT_EQ(sim.last_depth_rendering().labels[i], label::kFirstBox);
  EXPECT_NEAR(sim.last_depth_rendering().z[i], 3.9, 1e-4);
  EXPECT_EQ(f.mm[i], 3900);  // noise 0: exact to the millimetre
}

TEST(SimKinect1, DisparityModelMatchesTable6OfSeed003) {
  // Seed 003, table 6, with the distance column re-aligned (the PDF extraction dropped 1.2 m and
  // repeated 3.0 m): raw 10-bit disparity measured against a flat wall.
  const std::vector<std::pair<double, int>> table = {
      {1.0, 741}, {1.2, 800}, {1.4, 842}, {1.6, 874}, {1.8, 898}, {2.0, 917},  {2.2, 932},
      {2.4, 947}, {2.6, 958}, {2.8, 968}, {3.0, 976}, {3.5, 993}, {4.0, 1005}, {4.5, 1014}};
  double squared = 0;
  for (const auto& [metres, raw] : table) {
    const double model = kinect1::depth_from_raw(raw);
    EXPECT_NEAR(model, metres, 0.03) << "raw " << raw;
    squared += (model - metres) * (model - metres);
    EXPECT_NEAR(kinect1::raw_from_depth(metres), raw, 3) << metres << " m";
  }
  const double rmse = std::sqrt(squared / static_cast<double>(table.size()));
  EXPECT_LT(rmse, 0.02);  // the paper: 1.2 cm for its theoretical model
  // Quantisation: depth steps grow with the square of the distance (about z^2 / 348 per raw unit).
  const double step_1m = kinect1::depth_from_raw(kinect1::raw_from_depth(1.0) + 1) -
                         kinect1::depth_from_raw(kinect1::raw_from_depth(1.0));
  const double step_4m = kinect1::depth_from_raw(kinect1::raw_from_depth(4.0) + 1) -
                         kinect1::depth_from_raw(kinect1::raw_from_depth(4.0));
  EXPECT_NEAR(step_1m, 1.0 / 348, 0.0005);
  EXPECT_NEAR(step_4m / step_1m, 16, 2.5);
}

double depth_noise_at(double distance) {
  // A wall `distance` ahead: the spread of the depth error over the central pixels.
  auto s = parse_ok(corridor("kinect1", 1));
  s.room.boxes.push_back({"wall", {1 + distance + 0.05, 5, 1.5}, {0.1, 6, 3}, 0, {}});
  CameraSimulator sim(s, "cam");
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int frame = 0; frame < 3; ++frame) {
    const auto f = sim.depth(frame / sim.camera().fps);
    const auto& r = sim.last_depth_rendering();
    for (std::size_t i = 0; i < f.mm.size(); i += 7) {
      if (f.mm[i] == 0 || r.labels[i] != label::kFirstBox) continue;
      const double e = f.mm[i] / 1000.0 - r.z[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_GT(n, 1000);
  return std::sqrt(sum2 / n - (sum / n) * (sum / n));
}

TEST(SimKinect1, DepthNoiseGrowsWithTheSquareOfDistance) {
  const double near = depth_noise_at(1.5), far = depth_noise_at(4.0);
  EXPECT_GT(near, 0.001);
  EXPECT_LT(near, 0.01);
  EXPECT_NEAR(far / near, (4.0 * 4.0) / (1.5 * 1.5), 2.0);  // 7.1
}

TEST(SimTof, AmplitudeFallsWithTheSquareOfRange) {
  auto amplitude_at = [](double distance) {
    auto s = parse_ok(corridor("tof_p100", 0));
    s.room.boxes.push_back(
        {"wall", {1 + distance + 0.05, 5, 1.5}, {0.1, 6, 3}, 0, {{200, 200, 200}, 0.8}});
    CameraSimulator sim(s, "cam");
    const auto f = sim.tof(0);
    const auto centre = static_cast<std::size_t>(60 * 160 + 79);
    EXPECT_NEAR(f.depth[centre], distance, 0.002);
    return static_cast<double>(f.amplitude[centre]);
  };
  const double a2 = amplitude_at(2.0), a4 = amplitude_at(4.0);
  EXPECT_NEAR(a2, kTofAmplitudeAt1m * 0.8 / 4, 5);
  EXPECT_NEAR(a2 / a4, 4.0, 0.1);
}

const char* kPeople = R"(
name: people
seed: 3
room: { size: [8, 6, 3] }
cameras:
  kinect: { model: kinect1, position: [0.3, 0.3, 2.6], look_at: [4, 3, 0.9] }
  tof: { model: tof_p100, position: [4, 3, 2.9], look_at: [4, 3, 0] }
  hd: { model: rgb_fullhd, position: [7.7, 0.3, 2.4], look_at: [4, 3, 1.0] }
people:
  - { id: 4, height_m: 1.8, path: { kind: waypoints, points: [[1, 2], [7, 2]], speed_mps: 1.0 } }
  - { id: 9, beside: 4, offset_m: 0.7 }
  - { id: 2, height_m: 1.6, path: { kind: doorway, from: [4, 0.5], to: [4, 5.5], every_s: 8 } }
crowd: { count: 2, region: [2, 1, 6, 5] }
robot:
  path: { kind: waypoints, points: [[5, 4], [3, 4]], speed_mps: 0.3, loop: true }
)";

TEST(SimDeterminism, SameSeedSameBytesOtherSeedOtherBytes) {
  const auto s = parse_ok(kPeople);
  CameraSimulator a(s, "kinect"), b(s, "kinect");
  EXPECT_EQ(a.depth(2.5).mm, b.depth(2.5).mm);
  EXPECT_EQ(a.colour(2.5), b.colour(2.5));
  CameraSimulator ta(s, "tof"), tb(s, "tof");
  const auto fa = ta.tof(1.25), fb = tb.tof(1.25);
  EXPECT_EQ(fa.amplitude, fb.amplitude);
  EXPECT_EQ(0, std::memcmp(fa.depth.data(), fb.depth.data(), fa.depth.size() * sizeof(float)));
  auto other = s;
  other.cameras[0].seed = 99;
  CameraSimulator c(other, "kinect");
  EXPECT_NE(a.depth(2.5).mm, c.depth(2.5).mm);
  // Two frames differ in their noise even where nothing moves.
  EXPECT_NE(a.depth(0).mm, a.depth(1.0 / 30).mm);
}

// Sphere tracing against the body parts, independent of the renderer's closed-form
// intersections: distance to a capsule is distance to its segment minus the radius.
double capsule_distance(const Capsule& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = c.b - c.a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (c.a + ab * t)).norm() - c.radius;
}

TEST(SimTruth, MasksAreThePixelsWherePeopleAreNearest) {
  const auto s = parse_ok(kPeople);
  for (const std::string camera : {"kinect", "tof"}) {
    CameraSimulator sim(s, camera);
    const double t = 3.3;
    (void)(sim.is_tof() ? sim.tof(t).amplitude.size() : sim.depth(t).mm.size());
    const auto& r = sim.last_depth_rendering();
    const auto people = sim.motion().people(t);
    std::size_t person_pixels = 0, checked = 0, grazing_rays = 0;
    for (std::size_t i = 0; i < r.size(); i += (camera == "tof" ? 1 : 5)) {
      const int u = static_cast<int>(i) % r.width, v = static_cast<int>(i) / r.width;
      const Eigen::Vector3d o = sim.depth_view().pose().translation();
      const Eigen::Vector3d d = (sim.depth_view().point(u, v, 1.0) - o).normalized();
      // March to the first body surface, up to the rendered range (the room or a box).
      const double limit = std::isfinite(r.range[i]) ? r.range[i] : 50;
      auto nearest_body = [&](double along) {
        std::pair<double, std::uint32_t> best{1e9, 0};
        for (const auto& p : people) {
          if (!p.present) continue;
          for (const auto& part : body_parts(p)) {
            best = std::min(best, {capsule_distance(part.shape, o + d * along), p.id});
          }
        }
        return best;
      };
      double travelled = 0;
      std::uint32_t hit = 0;
      bool grazing = false;
      while (travelled < limit + 0.01) {
        const auto [nearest, who] = nearest_body(travelled);
        if (nearest < 1e-4) {
          // A real hit enters the body; a ray that only grazes it stays outside.
          grazing = nearest_body(travelled + 0.005).first > 0;
          hit = who;
          // The surface by bisection: sphere tracing stops short at oblique incidence.
          double lo = travelled - 2e-4, hi = travelled + 0.005;
          for (int k = 0; k < 40 && !grazing; ++k) {
            const double mid = (lo + hi) / 2;
            (nearest_body(mid).first > 0 ? lo : hi) = mid;
          }
          travelled = grazing ? travelled : hi;
          break;
        }
        travelled += std::max(nearest, 1e-4);
      }
      const bool rendered_person = label::is_person(r.labels[i]);
      if (grazing) {
        ++grazing_rays;
      } else if (hit != 0 && travelled < limit - 0.001) {
        EXPECT_EQ(r.labels[i], hit) << camera << " pixel " << u << "," << v;
        EXPECT_NEAR(r.range[i], travelled, 2e-4);
      } else if (hit == 0) {
        EXPECT_FALSE(rendered_person)
            << camera << " pixel " << u << "," << v << " label " << r.labels[i];
      }
      person_pixels += rendered_person ? 1 : 0;
      ++checked;
    }
    EXPECT_GT(person_pixels, checked / 200) << camera << ": people should be in view";
    EXPECT_LT(grazing_rays, person_pixels / 20 + 1) << camera;
  }
}

TEST(SimRgb, TheCubesTagsDecodeWithCornersWhereTheyProject) {
  auto s = parse_ok(kPeople);
  s.people.clear();  // nothing in front of the cube
  CameraSimulator sim(s, "hd");
  const double t = 2.0;
  const auto rgb = sim.colour(t);
  const auto& in = sim.camera().rgb;
  const std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> grey(
      image_u8_create(in.width, in.height), image_u8_destroy);
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const auto* p = &rgb[(static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) +
                            static_cast<std::size_t>(u)) *
                           3];
      grey->buf[v * grey->stride + u] =
          static_cast<std::uint8_t>((p[0] * 30 + p[1] * 59 + p[2] * 11) / 100);
    }
  }
  const std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                                tag36h11_destroy);
  const std::unique_ptr<apriltag_detector_t, void (*)(apriltag_detector_t*)> detector(
      apriltag_detector_create(), apriltag_detector_destroy);
  apriltag_detector_add_family(detector.get(), family.get());
  detector->quad_decimate = 1;
  detector->nthreads = 1;
  const std::unique_ptr<zarray_t, void (*)(zarray_t*)> found(
      apriltag_detector_detect(detector.get(), grey.get()), apriltag_detections_destroy);
  const auto robot = sim.motion().robot(t);
  ASSERT_TRUE(robot);
  const double half = s.robot->marker.cube_size_m / 2, tag = s.robot->marker.tag_size_m / 2;
  // Black-border corners of each face, in the cube frame (x front, y left, z up).
  auto corners_of = [&](int face) {
    std::vector<Eigen::Vector3d> c;
    const std::array<Eigen::Vector3d, 5> normals{
        Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0),
        Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1)};
    const Eigen::Vector3d& n = normals[static_cast<std::size_t>(face)];
    const Eigen::Vector3d up = face == 4 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d side = up.cross(n);
    for (const double a : {-1.0, 1.0}) {
      for (const double b : {-1.0, 1.0})
        c.push_back(robot->marker * (n * half + side * (a * tag) + up * (b * tag)));
    }
    return c;
  };
  int decoded = 0;
  for (int k = 0; k < zarray_size(found.get()); ++k) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found.get(), k, &det);
    const auto face =
        std::find(s.robot->marker.tag_ids.begin(), s.robot->marker.tag_ids.end(), det->id) -
        s.robot->marker.tag_ids.begin();
    ASSERT_LT(face, 5) << "decoded an id that is not on the cube: " << det->id;
    ++decoded;
    for (int c = 0; c < 4; ++c) {
      double best = 1e9;
      for (const auto& corner : corners_of(static_cast<int>(face))) {
        const auto px = sim.colour_view().project(corner);
        ASSERT_TRUE(px);
        best = std::min(best, std::hypot(px->x() - det->p[c][0], px->y() - det->p[c][1]));
      }
      EXPECT_LT(best, 1.5) << "tag " << det->id << " corner " << c;
    }
  }
  EXPECT_GE(decoded, 1);
}

TEST(SimMotion, WaypointsAreReachedOnTimeAndPausesHold) {
  PathSpec p;
  p.kind = PathSpec::Kind::kWaypoints;
  p.points = {{{0, 0}, 0}, {{3, 0}, 2.0}, {{3, 4}, 0}};
  p.speed_mps = 1.5;
  const auto tr = Trajectory::from_path(p, 1.0, 60, 0);
  EXPECT_NEAR((tr.at(1.0).xy - Eigen::Vector2d(0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((tr.at(3.0).xy - Eigen::Vector2d(3, 0)).norm(), 0, 1e-9);  // 3 m at 1.5 m/s
  EXPECT_NEAR((tr.at(4.5).xy - Eigen::Vector2d(3, 0)).norm(), 0, 1e-9);  // pausing
  EXPECT_NEAR(tr.at(4.5).velocity.norm(), 0, 1e-9);
  EXPECT_NEAR(tr.at(2.0).velocity.norm(), 1.5, 1e-9);
  EXPECT_NEAR(tr.at(4.5).heading_rad, 0, 1e-9);  // facing where it came from while standing
  EXPECT_NEAR((tr.at(5.0 + 4 / 1.5).xy - Eigen::Vector2d(3, 4)).norm(), 0, 1e-9);
  EXPECT_NEAR(tr.at(6.0).heading_rad, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR((tr.at(100).xy - Eigen::Vector2d(3, 4)).norm(), 0, 1e-9);  // stays at the end
  p.loop = true;
  const auto looped = Trajectory::from_path(p, 0, 60, 0);
  const double lap = 3 / 1.5 + 2 + 4 / 1.5 + 5 / 1.5;
  EXPECT_NEAR((looped.at(1.0).xy - looped.at(1.0 + 3 * lap).xy).norm(), 0, 1e-9);
}

TEST(SimMotion, DoorwayCrossesBackAndForthAndRandomWalksStayInTheirRegion) {
  const auto s = parse_ok(kPeople);
  const Motion m(s);
  auto person = [&](double t, std::uint32_t id) {
    for (const auto& p : m.people(t)) {
      if (p.id == id) return p;
    }
    ADD_FAILURE() << "no person " << id;
    return PersonState{};
  };
  EXPECT_NEAR(person(0, 2).xy.y(), 0.5, 1e-9);
  EXPECT_NEAR(person(6, 2).xy.y(), 5.5, 1e-9);     // crossed in 5 m / 1.2 m/s
  EXPECT_NEAR(person(13.5, 2).xy.y(), 0.5, 1e-9);  // and back after every_s = 8
  // Beside: 0.7 m to the left of person 4 walking +x, so at y = 2.7, same x.
  EXPECT_NEAR(person(2, 9).xy.y(), 2.7, 1e-9);
  EXPECT_NEAR(person(2, 9).xy.x(), person(2, 4).xy.x(), 1e-9);
  for (double t = 0; t < 60; t += 0.25) {
    for (const auto& p : m.people(t)) {
      if (p.id <= 9) continue;  // the crowd got ids after the listed people
      EXPECT_GE(p.xy.x(), 2 - 1e-9);
      EXPECT_LE(p.xy.x(), 6 + 1e-9);
      EXPECT_GE(p.xy.y(), 1 - 1e-9);
      EXPECT_LE(p.xy.y(), 5 + 1e-9);
      EXPECT_GE(p.height_m, 1.55);
      EXPECT_LE(p.height_m, 1.95);
    }
  }
  EXPECT_EQ(m.people(0).size(), 5U);
  // The crowd is drawn from the seed: the same scenario gives the same crowd.
  const Motion again(parse_ok(kPeople));
  EXPECT_EQ(again.people(17).back().xy, m.people(17).back().xy);
}

TEST(SimMotion, ACompanionTurnsCornersWithoutJumping) {
  // Person 2 of the demo walks beside person 1, whose path has right-angle corners and pauses.
  const Motion m(load_scenario_or_throw(fs::path(PTG_SOURCE_DIR) / "configs/scenarios/demo.yaml"));
  Eigen::Vector2d last = m.people(0)[1].xy;
  double fastest = 0;
  for (double t = 0.05; t < 60; t += 0.05) {
    const auto now = m.people(t)[1];
    ASSERT_EQ(now.id, 2U);
    fastest = std::max(fastest, (now.xy - last).norm() / 0.05);
    last = now.xy;
  }
  EXPECT_LT(fastest, 2.5) << "m/s: a walker 0.6 m beside one at 1.1 m/s turns, never teleports";
}

TEST(SimMotion, OdometryDriftsWithDistanceFromTheStart) {
  auto s = parse_ok(kPeople);
  s.robot->odometry.enabled = true;
  s.robot->odometry.drift_per_m = 0.05;
  const Motion m(s);
  const auto at_start = m.odometry(0);
  ASSERT_TRUE(at_start);
  EXPECT_NEAR(at_start->translation().norm(), 0, 1e-9);
  const auto later = m.odometry(30);
  const auto truth = m.robot(0)->base.inverse() * m.robot(30)->base;
  const double error = (later->translation() - truth.translation()).norm();
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, 4 * 0.05 * std::sqrt(9.0) * std::sqrt(2.0));  // 9 m travelled: 4 sigma
}

TEST(SimMotion, WithoutATurnRateTheHeadingStillJumpsAtCorners) {
  // lab.yaml's robot, which has no turn rate: positions along its path, the heading turning at
  // once at each corner, no yaw rate and no angle turned on the spot.
  const Motion m(load_scenario_or_throw(fs::path(PTG_SOURCE_DIR) / "configs/scenarios/lab.yaml"));
  const auto at = [&](double t) { return *m.robot(t); };
  const auto yaw = [](const RobotState& r) {
    return std::atan2(r.base.linear()(1, 0), r.base.linear()(0, 0));
  };
  // (2.5, 3.5) -> (6.5, 3.5) -> (6.5, 2.5) and back, 0.4 m/s, 2 s pauses at every point.
  EXPECT_NEAR((at(1).base.translation() - Eigen::Vector3d(2.5, 3.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(yaw(at(1)), 0, 1e-12);  // standing at the start: facing the first leg
  EXPECT_NEAR((at(7).base.translation() - Eigen::Vector3d(4.5, 3.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((at(13).base.translation() - Eigen::Vector3d(6.5, 3.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(yaw(at(13.999)), 0, 1e-12);  // pausing: the heading it arrived with
  EXPECT_NEAR(yaw(at(14.001)), -std::numbers::pi / 2, 1e-12);  // then at once the next leg's
  EXPECT_NEAR(yaw(at(20)), std::atan2(1.0, -4.0), 1e-12);
  for (double t = 0; t < 60; t += 0.37) {
    EXPECT_EQ(at(t).yaw_rate_rad_s, 0) << t;
    EXPECT_EQ(at(t).turned_rad, 0) << t;
  }
}

TEST(SimMotion, WithATurnRateTheRobotStopsAndTurnsAtTheRate) {
  PathSpec p;
  p.kind = PathSpec::Kind::kWaypoints;
  p.points = {{{0, 0}, 0}, {{3, 0}, 2.0}, {{3, 4}, 0}, {{0, 4}, 0}};
  p.speed_mps = 1.5;
  p.turn_rate_rad_s = 0.5;
  const auto tr = Trajectory::from_path(p, 0, 60, 0);
  const double pi = std::numbers::pi;
  // 3 m at 1.5 m/s; then a left turn of pi/2 on the spot, which takes (pi/2) / 0.5 = pi s,
  // then the 2 s pause (facing the next leg), 4 m, a second left turn, 3 m.
  const double turn1 = 2, pause = turn1 + pi, leg2 = pause + 2, turn2 = leg2 + 4 / 1.5;
  const double leg3 = turn2 + pi, end = leg3 + 2;
  EXPECT_NEAR((tr.at(turn1).xy - Eigen::Vector2d(3, 0)).norm(), 0, 1e-9);
  for (double f = 0; f <= 1.0; f += 0.125) {  // the heading moves linearly, the robot stands
    const auto s = tr.at(turn1 + f * pi);
    EXPECT_NEAR(s.heading_rad, f * pi / 2, 1e-9) << f;
    EXPECT_NEAR((s.xy - Eigen::Vector2d(3, 0)).norm(), 0, 1e-9) << f;
    EXPECT_NEAR(s.velocity.norm(), 0, 1e-12) << f;
    if (f > 0 && f < 1) {
      EXPECT_NEAR(s.yaw_rate_rad_s, 0.5, 1e-9) << f;
      EXPECT_NEAR(s.turned_rad, f * pi / 2, 1e-9) << f;
    }
  }
  EXPECT_NEAR(tr.at(pause + 1).heading_rad, pi / 2, 1e-9);  // pausing, turned
  EXPECT_EQ(tr.at(pause + 1).yaw_rate_rad_s, 0);
  EXPECT_NEAR((tr.at(pause + 1).xy - Eigen::Vector2d(3, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((tr.at(turn2).xy - Eigen::Vector2d(3, 4)).norm(), 0, 1e-9);
  EXPECT_NEAR(tr.at(turn2 + pi / 2).heading_rad, 3 * pi / 4, 1e-9);
  EXPECT_NEAR((tr.at(end).xy - Eigen::Vector2d(0, 4)).norm(), 0, 1e-9);
  EXPECT_NEAR(std::fabs(tr.at(end + 5).heading_rad), pi, 1e-9);  // no turn after the last leg
  EXPECT_NEAR(tr.at(end + 5).turned_rad, pi, 1e-9);
  // A right turn goes the other way; a reversal turns left by pi.
  p.points = {{{0, 0}, 0}, {{3, 0}, 0}, {{3, -4}, 0}, {{3, 0}, 0}};
  p.points[1].pause_s = 0;
  const auto right = Trajectory::from_path(p, 0, 60, 0);
  EXPECT_NEAR(right.at(2 + pi / 2).heading_rad, -pi / 4, 1e-9);
  EXPECT_NEAR(right.at(2 + pi / 2).yaw_rate_rad_s, -0.5, 1e-9);
  const double back = 2 + pi + 4 / 1.5;
  EXPECT_NEAR(right.at(back + pi).heading_rad, -pi / 2 + pi / 2, 1e-9);  // half of the 2 pi s
  EXPECT_NEAR(right.at(back + pi).yaw_rate_rad_s, 0.5, 1e-9);
  // A loop turns back to its first heading at the end of each lap, so the heading never jumps.
  p.points = {{{1, 1}, 1.0}, {{4, 1}, 0}, {{2.5, 3}, 0}};
  p.loop = true;
  const auto loop = Trajectory::from_path(p, 0, 60, 0);
  double last = loop.at(0).heading_rad, fastest = 0;
  for (double t = 0.01; t < 60; t += 0.01) {
    const double h = loop.at(t).heading_rad;
    fastest = std::max(fastest, std::fabs(std::remainder(h - last, 2 * pi)) / 0.01);
    last = h;
  }
  EXPECT_LT(fastest, 0.5 + 1e-6) << "rad/s: the heading only ever moves at the turn rate";
  const double lap = loop.keys().back().t;
  EXPECT_NEAR((loop.at(1.3).xy - loop.at(1.3 + 2 * lap).xy).norm(), 0, 1e-9);
  EXPECT_NEAR(std::remainder(loop.at(1.3).heading_rad - loop.at(1.3 + 2 * lap).heading_rad, 2 * pi),
              0, 1e-9);
  EXPECT_NEAR(loop.at(1.3 + 2 * lap).turned_rad, loop.at(1.3).turned_rad + 2 * 2 * pi,
              1e-9);  // 2 pi a lap
}

TEST(SimMotion, ASpinTurnsOnTheSpotAtItsRateForever) {
  const auto s = parse_ok(
      "name: spin\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, "
      "2], look_at: [2, 2, 1] }\nrobot:\n  path: { kind: spin, at: [4, 3], heading_deg: 30, "
      "turn_rate_deg_s: -20 }\n  odometry: { drift_per_m: 0.05, yaw_drift_deg_per_rad: 1.0 }\n");
  const Motion m(s);
  const double deg = std::numbers::pi / 180;
  for (const double t : {0.0, 1.0, 4.5, 17.99, 18.0, 59.0, 200.0}) {  // on past duration_s
    const auto r = m.robot(t);
    ASSERT_TRUE(r);
    const double yaw = std::atan2(r->base.linear()(1, 0), r->base.linear()(0, 0));
    EXPECT_NEAR(std::remainder(yaw - (30 - 20 * t) * deg, 2 * std::numbers::pi), 0, 1e-9) << t;
    EXPECT_NEAR((r->base.translation() - Eigen::Vector3d(4, 3, 0)).norm(), 0, 1e-12) << t;
    EXPECT_NEAR(r->yaw_rate_rad_s, -20 * deg, 1e-12) << t;
    EXPECT_NEAR(r->turned_rad, 20 * t * deg, 1e-9) << t;
    EXPECT_EQ(r->velocity.norm(), 0) << t;
  }
  // Odometry: no distance, so no position error; the heading drifts with the angle turned.
  const auto odom = m.odometry(30);
  ASSERT_TRUE(odom);
  const auto truth = m.robot(0)->base.inverse() * m.robot(30)->base;
  EXPECT_NEAR((odom->translation() - truth.translation()).norm(), 0, 1e-12);
  const Eigen::Matrix3d err = truth.linear().transpose() * odom->linear();
  const double yaw_error = std::fabs(std::atan2(err(1, 0), err(0, 0)));
  EXPECT_GT(yaw_error, 0);
  EXPECT_LT(yaw_error, 4 * 1.0 * deg * std::sqrt(10.47));  // 600 deg = 10.47 rad: 4 sigma
  EXPECT_NEAR(m.odometry(0)->translation().norm(), 0, 1e-12);
}

// A robot spinning at 30 deg/s in the middle of an 8 x 8 m room, with a Kinect v1 riding on it
// (eye, level, 1 m up) and two ToF cameras looking down at its front, one riding on it and one
// fixed where the first is at t = 0; a person 2 m ahead of the robot at t = 0, another 2 m to
// its left (where it faces after 3 s).
const char* kSpinner = R"(
name: spinner
seed: 4
room: { size: [8, 8, 3] }
cameras:
  eye: { model: kinect1, mount: robot, position: [0.3, 0, 1.0], look_at: [2.3, 0, 1.0], noise: 0 }
  down: { model: tof_p100, mount: robot, position: [0.1, 0, 0.7], look_at: [0.8, 0, 0], noise: 0 }
  down_fixed: { model: tof_p100, position: [4.1, 4, 0.7], look_at: [4.8, 4, 0], noise: 0 }
people:
  - { id: 1, path: { kind: stand, at: [6, 4] } }
  - { id: 2, path: { kind: stand, at: [4, 6] } }
robot:
  path: { kind: spin, at: [4, 4], turn_rate_deg_s: 30 }
)";

TEST(SimCamera, ACameraOnTheRobotMovesWithItsBase) {
  const auto s = parse_ok(kSpinner);
  const auto& eye = *s.camera("eye");
  EXPECT_EQ(eye.mount, Mount::kRobot);
  EXPECT_NEAR((eye.base_T_camera.translation() - Eigen::Vector3d(0.3, 0, 1.0)).norm(), 0, 1e-12);
  EXPECT_NEAR((eye.base_T_camera.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  const Motion m(s);
  // The file's pose is that at t = 0: the robot's start times the mount.
  EXPECT_TRUE(eye.pose.isApprox(m.robot(0)->base * eye.base_T_camera, 1e-12));
  CameraSimulator sim(s, "eye");
  EXPECT_TRUE(sim.on_robot());
  for (const double t : {0.0, 1.234, 3.0, 7.7}) {
    (void)sim.depth(t);
    const Eigen::Isometry3d expected = m.robot(t)->base * eye.base_T_camera;
    EXPECT_TRUE(sim.depth_view().pose().isApprox(expected, 1e-12)) << t;
    EXPECT_TRUE(m.camera_pose(eye, t).isApprox(expected, 1e-12)) << t;
    (void)sim.colour(t);
    EXPECT_TRUE(sim.colour_view().pose().isApprox(expected, 1e-12)) << t;
  }
  // The optical axis after 3 s (90 deg): along world +y, from 0.3 m in front of the base.
  EXPECT_NEAR((m.camera_pose(eye, 3).translation() - Eigen::Vector3d(4, 4.3, 1)).norm(), 0, 1e-9);
  EXPECT_NEAR((m.camera_pose(eye, 3).linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 0, 1e-9);
  // The same instant renders the same bytes, whatever was rendered before.
  CameraSimulator other(s, "eye");
  (void)sim.depth(5.0);
  EXPECT_EQ(sim.depth(1.234).mm, other.depth(1.234).mm);
  EXPECT_EQ(sim.colour(0).size(), other.colour(0).size());
  EXPECT_EQ(sim.colour(0), other.colour(0));
}

TEST(SimCamera, ACameraOnTheRobotSeesPeopleWhereItsPoseAtTProjectsThem) {
  const auto s = parse_ok(kSpinner);
  CameraSimulator sim(s, "eye");
  const auto& in = sim.camera().depth;
  // At t = 0 the robot faces person 1; after 3 s at 30 deg/s it faces person 2.
  for (const auto& [t, seen, unseen] :
       {std::tuple{0.0, 1U, 2U}, std::tuple{3.0, 2U, 1U}, std::tuple{12.0, 1U, 2U}}) {
    const auto depth = sim.depth(t);
    const auto& r = sim.last_depth_rendering();
    const auto person = sim.motion().people(t)[seen - 1];
    // The person's axis at the camera's height, projected with the pose at t, computed here.
    const Eigen::Isometry3d pose = sim.motion().robot(t)->base * sim.camera().base_T_camera;
    const Eigen::Vector3d c = pose.inverse() * Eigen::Vector3d(person.xy.x(), person.xy.y(), 1.0);
    ASSERT_GT(c.z(), 0) << t;
    const auto u = static_cast<int>(std::lround(in.fx * c.x() / c.z() + in.cx));
    const auto v = static_cast<int>(std::lround(in.fy * c.y() / c.z() + in.cy));
    ASSERT_TRUE(u >= 0 && v >= 0 && u < in.width && v < in.height) << t;
    const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width) +
                   static_cast<std::size_t>(u);
    EXPECT_EQ(r.labels[i], seen) << "t = " << t;
    // The axis is 1.7 m ahead; the body's surface (torso r 0.13 m, an arm) 0.1 to 0.3 m nearer.
    EXPECT_GT(r.z[i], 1.35) << t;
    EXPECT_LT(r.z[i], 1.65) << t;
    EXPECT_NEAR(depth.mm[i] / 1000.0, r.z[i], 0.01) << t;
    EXPECT_EQ(std::count(r.labels.begin(), r.labels.end(), unseen), 0) << t;
  }
}

TEST(SimCamera, ACameraOnTheRobotDoesNotSeeTheRobot) {
  const auto s = parse_ok(kSpinner);
  CameraSimulator riding(s, "down"), fixed(s, "down_fixed");
  const auto a = riding.tof(0), b = fixed.tof(0);  // one pose at t = 0
  EXPECT_TRUE(riding.depth_view().pose().isApprox(fixed.depth_view().pose(), 1e-9));
  const auto& in = riding.camera().depth;
  const auto robot_pixels = [](const RenderedView& r) {
    return std::count_if(r.labels.begin(), r.labels.end(),
                         [](std::uint16_t l) { return l == label::kRobot || l == label::kMarker; });
  };
  // The fixed camera sees the base's top at the bottom of its image, under 0.4 m away...
  EXPECT_GT(robot_pixels(fixed.last_depth_rendering()), 100);
  // ...where the riding camera, leaving out the robot it is mounted on, sees the floor beyond.
  EXPECT_EQ(robot_pixels(riding.last_depth_rendering()), 0);
  const int bottom = in.height - 3;
  for (int u = in.width / 4; u < 3 * in.width / 4; ++u) {
    const auto i = static_cast<std::size_t>(bottom) * static_cast<std::size_t>(in.width) +
                   static_cast<std::size_t>(u);
    EXPECT_LT(b.depth[i], 0.4F) << u;
    EXPECT_GT(a.depth[i], 0.5F) << u;
  }
}

struct BadCase {
  const char* text;
  const char* expected;  // a substring of the formatted diagnostics
};

TEST(SimScenario, EveryMistakeIsReportedWithItsLineAndColumn) {
  const std::vector<BadCase> cases = {
      {"name: x\nroom: { size: [8, 6, 3] }\ncamras: {}\n",
       "bad.yaml:3:1: error: camras: unknown key 'camras'"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinnect1, position: [1, 1, 2], "
       "look_at: [2, 2, 1] }\n",
       "bad.yaml:4:15: error: cameras.c.model: unknown camera model 'kinnect1'"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2] "
       "}\n",
       "cameras.c.look_at: missing"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: tof_p100, fps: 500, position: "
       "[1, 1, 2], look_at: [2, 2, 1] }\n",
       "bad.yaml:4:30: error: cameras.c.fps: 500 is out of range: expected 0.1..160 Hz"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
       "look_at: [2, 2, 1] }\npeople:\n  - { height_m: 2.9, path: { kind: stand, at: [1, 1] } }\n",
       "bad.yaml:6:17: error: people[0].height_m: 2.9 is out of range"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
       "look_at: [2, 2, 1] }\npeople:\n  - { path: { kind: random-walk } }\n",
       "people[0].path.kind: unknown path kind 'random-walk'"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
       "look_at: [2, 2, 1] }\npeople:\n  - { beside: 5 }\n",
       "people[0].beside: no person with id 5"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
       "look_at: [2, 2, 1] }\npeople:\n  - { path: { kind: waypoints, points: [[1, 1], [12, 1]] } "
       "}\n",
       "bad.yaml:6:49: error: people[0].path.points[1]: (12, 1) is outside the room"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
       "look_at: [1, 1, 2] }\n",
       "look_at equals position"},
      {"name: x\nroom:\n\tsize: [8, 6, 3]\n", "bad.yaml:3:"},
      {"name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
       "look_at: [2, 2, 1] }\nrobot:\n  path: { kind: stand, at: [2, 2] }\n  marker: { tag_size_m: "
       "0.4 }\n",
       "robot.marker.tag_size_m: the tag must be smaller than the cube face"},
  };
  const std::string room_and_camera =
      "name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1, 2], "
      "look_at: [2, 2, 1] }\n";
  const std::vector<BadCase> more = {
      {"people:\n  - { id: 990, path: { kind: stand, at: [1, 1] } }\ncrowd: { count: 20, region: "
       "[1, 1, 5, 5] }\n",
       "crowd.count: person ids would pass 999"},
      {"crowd: { count: 2, region: [5, 5, 1, 1] }\n", "crowd.region: expected x_min < x_max"},
      {"crowd: { region: [1, 1, 5, 5] }\n", "crowd.count: missing"},
      {"robot:\n  path: { kind: stand, at: [2, 2] }\n  base_size: [0.5, 0.5, 1.5]\n",
       "robot.marker.centre_height_m: the cube would sink into the robot base"},
      {"robot:\n  path: { kind: waypoints, points: [[2, 2], [20, 3]] }\n",
       "robot.path.points[1]: (20, 3) is outside the room"},
      {"people:\n  - { path: { kind: random_walk, region: [1, 1, 9, 5] } }\n",
       "people[0].path.region: (9, 5) is outside the room"},
      {"people:\n  - { path: { kind: spin, at: [1, 1], turn_rate_deg_s: 10 } }\n",
       "bad.yaml:6:21: error: people[0].path.kind: spin is the robot's path"},
      {"people:\n  - { path: { kind: waypoints, points: [[1, 1], [2, 2]], turn_rate_deg_s: 10 } "
       "}\n",
       "bad.yaml:6:75: error: people[0].path.turn_rate_deg_s: only the robot's path turns"},
      {"robot:\n  path: { kind: spin, at: [2, 2] }\n",
       "robot.path.turn_rate_deg_s: missing: a spin path needs turn_rate_deg_s"},
      {"robot:\n  path: { kind: spin, at: [2, 2], turn_rate_deg_s: 0 }\n",
       "bad.yaml:6:52: error: robot.path.turn_rate_deg_s: a spin needs a rate other than 0"},
      {"robot:\n  path: { kind: waypoints, points: [[1, 1], [2, 2]], turn_rate_deg_s: -5 }\n",
       "robot.path.turn_rate_deg_s: -5 is out of range: expected 0..720 deg/s"},
      {"robot:\n  path: { kind: waypoints, points: [[1, 1], [2, 2]], heading_deg: 90 }\n",
       "robot.path.heading_deg: only a spin path has a starting heading"},
  };
  for (const auto& c : more) {
    const auto errors = parse_errors(room_and_camera + c.text);
    EXPECT_NE(errors.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in:\n"
                                                          << errors;
  }
  EXPECT_NE(parse_errors("name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, "
                         "position: [9, 1, 2], look_at: [2, 2, 1] }\n")
                .find("bad.yaml:4:34: error: cameras.c.position: (9, 1) is outside the room"),
            std::string::npos);
  for (const auto& c : cases) {
    const auto errors = parse_errors(c.text);
    EXPECT_NE(errors.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in:\n"
                                                          << errors;
  }
  // A camera on the robot needs a robot; mount is world or robot.
  const std::string mounted =
      "name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, mount: robot, "
      "position: [0.3, 0, 0.5], look_at: [2, 0, 0.5] }\n";
  EXPECT_NE(parse_errors(mounted).find("bad.yaml:4:31: error: cameras.c.mount: camera 'c' is "
                                       "mounted on the robot, but the scenario has no robot"),
            std::string::npos)
      << parse_errors(mounted);
  (void)parse_ok(mounted + "robot:\n  path: { kind: stand, at: [2, 2] }\n");
  const auto wrong_mount = parse_errors(
      "name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, mount: robbot, "
      "position: [1, 1, 2], look_at: [2, 2, 1] }\n");
  EXPECT_NE(wrong_mount.find("bad.yaml:4:31: error: cameras.c.mount: expected world or robot, got "
                             "'robbot'"),
            std::string::npos)
      << wrong_mount;
  EXPECT_NE(wrong_mount.find("did you mean 'robot'"), std::string::npos) << wrong_mount;
  // In the base frame a camera may sit at negative x and y, but not below the floor.
  EXPECT_NE(parse_errors("name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, "
                         "mount: robot, position: [-0.3, 0, -0.1], look_at: [2, 0, 0.5] }\nrobot:"
                         "\n  path: { kind: stand, at: [2, 2] }\n")
                .find("cameras.c.position: the camera is below the floor"),
            std::string::npos);
  // Several mistakes: all of them, in one pass.
  const auto many = parse_errors(
      "name: x\nroom: { size: [8, 6, 3] }\ncameras:\n  c: { model: kinect1, position: [1, 1], "
      "look_at: [2, 2, 1], nois: 1 }\n");
  EXPECT_NE(many.find("cameras.c.position"), std::string::npos) << many;
  EXPECT_NE(many.find("cameras.c.nois"), std::string::npos) << many;
  EXPECT_NE(many.find("did you mean 'noise'"), std::string::npos) << many;
}

TEST(SimScenario, TheShippedScenariosAreValid) {
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(PTG_SOURCE_DIR) / "configs/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    files::Diagnostics d;
    const auto s = load_scenario(entry.path(), d);
    EXPECT_FALSE(d.has_errors()) << d.format();
    EXPECT_FALSE(s.cameras.empty()) << entry.path();
  }
}

TEST(SimPreview, TheMapNamesEveryCameraAndPerson) {
  const auto s = parse_ok(kPeople);
  const auto svg = preview_svg(s);
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  for (const auto& c : s.cameras)
    EXPECT_NE(svg.find(">" + c.name + " ("), std::string::npos) << c.name;
  for (const auto& p : s.people)
    EXPECT_NE(svg.find("person " + std::to_string(p.id) + ","), std::string::npos);
  EXPECT_NE(svg.find("robot, cube"), std::string::npos);
}

}  // namespace
}  // namespace ptg::sim
