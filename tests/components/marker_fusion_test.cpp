// marker.fusion's core: the cube model and its file, the two Kalman levels on views
// drawn from a known moving cube, outlier rejection, bad input, and odometry refinement.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "components/marker/core/cube_fusion.hpp"
#include "components/marker/core/cube_model.hpp"
#include "components/marker/core/odometry_refinement.hpp"
#include "components/marker/cube_model_file.hpp"

namespace ptg::marker {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr std::int64_t kFrameNs = 33'333'333;

CubeModel simulator_cube() {
  CubeModel m;
  m.tag_size_m = 0.24;
  const Face faces[] = {Face::kFront, Face::kLeft, Face::kBack, Face::kRight, Face::kTop};
  for (int id = 0; id < 5; ++id) m.tags.push_back({id, face_pose(faces[id], 0.30)});
  m.cube_T_chassis = Eigen::Translation3d(0, 0, -1.10) * Eigen::Isometry3d::Identity();
  return m;
}

// The cube drives a circle of radius 1.5 m at 0.4 m/s, turning with it, 1.1 m above the floor:
// its yaw rate is 0.27 rad/s; plus a spin on the spot at 0.5 rad/s after 10 s.
Eigen::Isometry3d truth_at(double t) {
  const double r = 1.5, w = 0.4 / r;
  const double turn = t < 10 ? w * t : w * 10 + 0.5 * (t - 10);
  const double a = t < 10 ? w * t : w * 10;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(3 + r * std::cos(a), 3 + r * std::sin(a), 1.1);
  pose.linear() =
      Eigen::AngleAxisd(turn + std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

Matrix6d view_covariance(double position_sigma, double rotation_sigma) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << Eigen::Vector3d::Constant(position_sigma * position_sigma),
      Eigen::Vector3d::Constant(rotation_sigma * rotation_sigma);
  return c;
}

// A view of `tag` of the true cube with noise drawn from `covariance` (world frame, left).
TagView view_of(const CubeModel& m, int tag, const std::string& camera, double t,
                const Matrix6d& covariance, std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Matrix<double, 6, 1> e;
  for (int i = 0; i < 6; ++i) e[i] = n(rng);
  const Eigen::Matrix<double, 6, 1> d = Eigen::LLT<Matrix6d>(covariance).matrixL() * e;
  TagView v;
  v.id = tag;
  v.camera = camera;
  v.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  v.world_T_tag = truth_at(t) * m.tag(tag)->cube_T_tag;
  v.world_T_tag.linear() = exp_rotation(d.tail<3>()) * v.world_T_tag.linear();
  v.world_T_tag.translation() += d.head<3>();
  v.covariance = covariance;
  return v;
}

struct Errors {
  double position_rms_m = 0;
  double rotation_rms_deg = 0;
  int fixes = 0;
};

// Views at 30 Hz for `seconds`: every camera sees the tags it is given; errors of the fixes after
// the first second.
Errors run(CubeFusion& fusion, const std::vector<std::pair<std::string, std::vector<int>>>& cameras,
           double seconds, double position_sigma, double rotation_sigma, unsigned seed = 3) {
  std::mt19937 rng(seed);
  const auto cov = view_covariance(position_sigma, rotation_sigma);
  double sp = 0, sr = 0;
  Errors out;
  for (int k = 0; k * kFrameNs < static_cast<std::int64_t>(seconds * 1e9); ++k) {
    const double t = static_cast<double>(k * kFrameNs) / 1e9;
    for (const auto& [camera, tags] : cameras) {
      for (const int tag : tags) fusion.add(view_of(fusion.model(), tag, camera, t, cov, rng));
    }
    const auto fix = fusion.step();
    if (!fix || t < 1) continue;
    const Eigen::Isometry3d truth = truth_at(t);
    sp += (fix->world_T_cube.translation() - truth.translation()).squaredNorm();
    sr += std::pow(
        log_rotation(fix->world_T_cube.linear() * truth.linear().transpose()).norm() / kDeg, 2);
    ++out.fixes;
  }
  out.position_rms_m = std::sqrt(sp / out.fixes);
  out.rotation_rms_deg = std::sqrt(sr / out.fixes);
  return out;
}

TEST(CubeModel, FacesPointOutwardsWithTheSimulatorsUpDirections) {
  const Eigen::Vector3d normals[] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
  const Eigen::Vector3d ups[] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}};
  const Face faces[] = {Face::kFront, Face::kLeft, Face::kBack, Face::kRight, Face::kTop};
  for (int i = 0; i < 5; ++i) {
    const auto pose = face_pose(faces[i], 0.3);
    EXPECT_TRUE(pose.linear().col(2).isApprox(normals[i])) << face_name(faces[i]);
    EXPECT_TRUE(pose.linear().col(1).isApprox(ups[i])) << face_name(faces[i]);
    EXPECT_NEAR(pose.linear().determinant(), 1, 1e-12);
    EXPECT_TRUE(pose.translation().isApprox(0.15 * normals[i]));
  }
  EXPECT_TRUE(simulator_cube().problems().empty());
}

TEST(CubeModel, ProblemsAreNamed) {
  auto m = simulator_cube();
  m.tags.push_back(m.tags.front());
  m.tag_size_m = 0;
  const auto p = m.problems();
  ASSERT_EQ(p.size(), 2U);
  EXPECT_NE(p[0].find("tag_size_m"), std::string::npos);
  EXPECT_NE(p[1].find("id 0 twice"), std::string::npos);
}

TEST(CubeModelFile, ReadsFacesPosesChassisAndCameras) {
  files::Diagnostics d;
  const auto m = parse_cube_model(R"(cube_frame: box
chassis_frame: base
cube_size_m: 0.30
tag_size_m: 0.24
tags:
  - { id: 0, face: front }
  - { id: 9, position: [0.1, 0, 0.2], rpy_deg: [0, 0, 90] }
chassis: { position: [0, 0, -1.1] }
cameras:
  - { frame: cam_optical, position: [0.3, 0, 0.45], look_at: [2.3, 0, 0.45] }
)",
                                  "cube.yaml", d);
  ASSERT_FALSE(d.has_errors()) << d.format();
  EXPECT_EQ(m.cube_frame, "box");
  EXPECT_EQ(m.chassis_frame, "base");
  ASSERT_EQ(m.tags.size(), 2U);
  EXPECT_TRUE(m.tag(0)->cube_T_tag.isApprox(face_pose(Face::kFront, 0.3)));
  EXPECT_TRUE(m.tag(9)->cube_T_tag.linear().col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(m.cube_T_chassis.translation().z(), -1.1, 1e-12);
  ASSERT_EQ(m.cameras.size(), 1U);
  // Optical z along the chassis' x, image x to the right (chassis -y), image y down.
  const auto& r = m.cameras[0].chassis_T_camera.linear();
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(r.col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(r.col(1).isApprox(-Eigen::Vector3d::UnitZ()));
}

TEST(CubeModelFile, ErrorsNameLineColumnAndWhatIsExpected) {
  files::Diagnostics d;
  parse_cube_model(R"(tag_size_m: 0.24
tags:
  - { id: 0, face: frnt }
  - { id: 1, face: left }
  - { id: 700, position: [0, 0] }
colour: red
)",
                   "bad.yaml", d);
  const auto text = d.format();
  EXPECT_NE(text.find("bad.yaml:3:"), std::string::npos) << text;
  EXPECT_NE(text.find("unknown face 'frnt'"), std::string::npos) << text;
  EXPECT_NE(text.find("did you mean 'front'"), std::string::npos) << text;
  EXPECT_NE(text.find("needs cube_size_m"), std::string::npos) << text;
  EXPECT_NE(text.find("tags[2].id"), std::string::npos) << text;
  EXPECT_NE(text.find("tags[2].position"), std::string::npos) << text;
  EXPECT_NE(text.find("bad.yaml:6:1"), std::string::npos) << text;
  EXPECT_NE(text.find("unknown key 'colour'"), std::string::npos) << text;

  files::Diagnostics missing;
  load_cube_model("/nonexistent/cube.yaml", missing);
  EXPECT_NE(missing.format().find("/nonexistent/cube.yaml"), std::string::npos);
  EXPECT_THROW(load_cube_model_or_throw("/nonexistent/cube.yaml"), std::runtime_error);
}

TEST(Rotations, LeftJacobianMatchesFiniteDifferences) {
  const Eigen::Vector3d r(0.7, -1.9, 0.4);
  const Eigen::Matrix3d j = left_jacobian(r);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[i] = 1e-6;
    const Eigen::Vector3d left = log_rotation(exp_rotation(r + d) * exp_rotation(r).transpose());
    EXPECT_TRUE((left / 1e-6).isApprox(j.col(i), 1e-4)) << i;
  }
  EXPECT_TRUE(log_rotation(exp_rotation(r)).isApprox(r));
}

TEST(Rotations, WorldCovarianceTurnsWithTheCamera) {
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  world_T_camera.linear() =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << 1e-4, 4e-4, 9e-4, 1e-6, 1e-6, 1e-6;
  const auto w = world_covariance(world_T_camera, Eigen::Isometry3d::Identity(), c);
  // Camera x is world y, camera y is world -x.
  EXPECT_NEAR(w(0, 0), 4e-4, 1e-12);
  EXPECT_NEAR(w(1, 1), 1e-4, 1e-12);
  EXPECT_NEAR(w(2, 2), 9e-4, 1e-12);
}

TEST(CubeFusion, TwoCamerasOnTheSameTagsBeatOne) {
  const std::vector<std::pair<std::string, std::vector<int>>> one = {{"a", {0, 1}}};
  const std::vector<std::pair<std::string, std::vector<int>>> two = {{"a", {0, 1}}, {"b", {0, 1}}};
  CubeFusion single(simulator_cube(), {});
  CubeFusion pair(simulator_cube(), {});
  const auto e1 = run(single, one, 20, 0.006, 1.0 * kDeg);
  const auto e2 = run(pair, two, 20, 0.006, 1.0 * kDeg);
  EXPECT_GT(e1.fixes, 500);
  EXPECT_LT(e2.position_rms_m, 0.8 * e1.position_rms_m);
  EXPECT_LT(e2.rotation_rms_deg, 0.8 * e1.rotation_rms_deg);
  // The filter also smooths: each view's own error is 6 mm and 1 degree on each axis.
  EXPECT_LT(e2.position_rms_m, 0.006 * std::sqrt(3.0));
  EXPECT_LT(e2.rotation_rms_deg, 1.0);
  EXPECT_EQ(pair.stats().pose_jumps, 0U);
  EXPECT_EQ(pair.stats().restarts, 1U);
}

TEST(CubeFusion, FollowsTheSpinWithoutLag) {
  // The spin at 0.5 rad/s after 10 s: a constant-velocity rotation state keeps up with it.
  CubeFusion fusion(simulator_cube(), {});
  const auto e = run(fusion, {{"a", {0, 1, 4}}, {"b", {2, 3, 4}}}, 20, 0.003, 0.3 * kDeg);
  EXPECT_LT(e.position_rms_m, 0.004);
  EXPECT_LT(e.rotation_rms_deg, 0.4);
  const auto p = fusion.predict(fusion.last()->stamp_ns + 100'000'000);
  ASSERT_TRUE(p);
  const double t = static_cast<double>(p->stamp_ns) / 1e9;
  // Holding the last fix would be 0.05 rad = 2.9 degrees off.
  EXPECT_LT(log_rotation(p->world_T_cube.linear() * truth_at(t).linear().transpose()).norm() / kDeg,
            1.2);
  EXPECT_NEAR(p->angular_velocity.z(), 0.5, 0.15);
  EXPECT_GT(p->covariance(0, 0), fusion.last()->covariance(0, 0));
}

TEST(CubeFusion, ATagInconsistentWithTheOthersIsDroppedAndCounted) {
  CubeFusion clean(simulator_cube(), {});
  CubeFusion dirty(simulator_cube(), {});
  std::mt19937 rng(5);
  const auto cov = view_covariance(0.003, 0.3 * kDeg);
  double worst = 0;
  for (int k = 0; k < 90; ++k) {
    const double t = static_cast<double>(k * kFrameNs) / 1e9;
    std::mt19937 same = rng;
    for (int tag : {0, 1, 4}) {
      clean.add(view_of(clean.model(), tag, "a", t, cov, same));
      auto v = view_of(dirty.model(), tag, "a", t, cov, rng);
      // Tag 1, misplaced on the cube (or a flipped pose): 12 cm and 20 degrees off, every frame.
      if (tag == 1) {
        v.world_T_tag.translation() += Eigen::Vector3d(0.12, 0, 0);
        v.world_T_tag.linear() =
            exp_rotation(Eigen::Vector3d(0, 0, 20 * kDeg)) * v.world_T_tag.linear();
      }
      dirty.add(v);
    }
    const auto a = clean.step();
    const auto b = dirty.step();
    ASSERT_TRUE(a && b);
    worst = std::max(worst, (a->world_T_cube.translation() - b->world_T_cube.translation()).norm());
  }
  EXPECT_EQ(dirty.stats().inconsistent_tags, 90U);
  EXPECT_EQ(clean.stats().inconsistent_tags, 0U);
  EXPECT_LT(worst, 0.006);  // tags 0 and 4 alone: within the views' noise of the clean run
}

TEST(CubeFusion, AJumpIsRejectedThenReacquiredWhenItPersists) {
  CubeFusionConfig config;
  config.reacquire_after_s = 0.5;
  CubeFusion fusion(simulator_cube(), config);
  std::mt19937 rng(7);
  const auto cov = view_covariance(0.003, 0.3 * kDeg);
  int rejected_steps = 0;
  for (int k = 0; k < 120; ++k) {
    const double t = static_cast<double>(k * kFrameNs) / 1e9;
    for (int tag : {0, 1}) {
      auto v = view_of(fusion.model(), tag, "a", t, cov, rng);
      if (k >= 60) v.world_T_tag.translation() += Eigen::Vector3d(1.0, 0, 0);  // relocated
      fusion.add(v);
    }
    const auto fix = fusion.step();
    if (!fix) {
      ++rejected_steps;
      continue;
    }
    if (k >= 60) {
      // After the reacquisition the filter follows the views again.
      EXPECT_NEAR((fix->world_T_cube.translation() - truth_at(t).translation()).x(), 1.0, 0.05);
    }
  }
  EXPECT_GT(fusion.stats().pose_jumps, 0U);
  EXPECT_EQ(fusion.stats().restarts, 2U);  // the first fix and the reacquisition
  // Half a second of frames at 30 Hz was refused before the reacquisition.
  EXPECT_GE(rejected_steps, 14);
  EXPECT_LE(rejected_steps, 16);
}

TEST(CubeFusion, BadViewsAreCountedAndChangeNothing) {
  CubeFusion fusion(simulator_cube(), {});
  std::mt19937 rng(9);
  const auto cov = view_covariance(0.003, 0.3 * kDeg);
  for (int k = 0; k < 30; ++k) {
    fusion.add(view_of(fusion.model(), 0, "a", static_cast<double>(k * kFrameNs) / 1e9, cov, rng));
    ASSERT_TRUE(fusion.step());
  }
  const auto before = *fusion.last();
  auto unknown = view_of(fusion.model(), 0, "a", 1.0, cov, rng);
  unknown.id = 42;
  EXPECT_EQ(fusion.add(unknown), ViewOutcome::kUnknownTag);
  auto nan = view_of(fusion.model(), 0, "a", 1.0, cov, rng);
  nan.world_T_tag.translation().x() = std::nan("");
  EXPECT_EQ(fusion.add(nan), ViewOutcome::kMalformed);
  auto not_pd = view_of(fusion.model(), 0, "a", 1.0, cov, rng);
  not_pd.covariance(0, 0) = -1;
  EXPECT_EQ(fusion.add(not_pd), ViewOutcome::kMalformed);
  auto late = view_of(fusion.model(), 0, "a", 0.5, cov, rng);
  EXPECT_EQ(fusion.add(late), ViewOutcome::kLate);
  EXPECT_FALSE(fusion.step());
  EXPECT_EQ(fusion.stats().unknown_tags, 1U);
  EXPECT_EQ(fusion.stats().malformed, 2U);
  EXPECT_EQ(fusion.stats().late_views, 1U);
  EXPECT_TRUE(fusion.last()->world_T_cube.isApprox(before.world_T_cube));

  CubeFusionConfig bad;
  bad.gate_chi2 = -1;
  bad.lost_after_s = 0.5;
  try {
    CubeFusion f(simulator_cube(), bad);
    ADD_FAILURE() << "accepted a bad config";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gate_chi2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reacquire_after_s"), std::string::npos) << e.what();
  }
}

TEST(CubeFusion, TheCubeIsLostAfterLostAfterSAndRestarts) {
  CubeFusion fusion(simulator_cube(), {});
  std::mt19937 rng(11);
  const auto cov = view_covariance(0.003, 0.3 * kDeg);
  fusion.add(view_of(fusion.model(), 0, "a", 0.0, cov, rng));
  ASSERT_TRUE(fusion.step());
  EXPECT_TRUE(fusion.predict(1'000'000'000));
  EXPECT_FALSE(fusion.predict(2'500'000'000));
  fusion.add(view_of(fusion.model(), 0, "a", 3.0, cov, rng));
  const auto fix = fusion.step();
  ASSERT_TRUE(fix);
  EXPECT_TRUE(fix->restarted);
  EXPECT_EQ(fusion.stats().restarts, 2U);
}

// Odometry drifting at 2 cm and 0.5 degree per metre, driven 0.4 m/s straight ahead.
// The wheels over-read the distance by 2 % and turn the heading by c per metre; the odometry
// integrates along its own heading (a gentle arc).
Eigen::Isometry3d drifted_odometry(double t) {
  const double x = 0.4 * t, c = 0.5 * kDeg;
  return Eigen::Translation3d(1.02 / c * std::sin(c * x), 1.02 / c * (1 - std::cos(c * x)), 0) *
         Eigen::AngleAxisd(c * x, Eigen::Vector3d::UnitZ());
}

Eigen::Isometry3d base_truth(double t) {
  return Eigen::Translation3d(2, 1, 0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
         Eigen::Translation3d(0.4 * t, 0, 0);
}

TEST(OdometryRefinement, ReanchoringAtFixesBoundsTheDrift) {
  OdometryRefinement anchored;
  OdometryRefinement once;
  double worst_anchored = 0, worst_once = 0;
  for (int k = 0; k <= 50 * 30; ++k) {
    const double t = k * 0.02;
    const auto stamp = static_cast<std::int64_t>(std::llround(t * 1e9));
    anchored.add_odometry(stamp, drifted_odometry(t));
    once.add_odometry(stamp, drifted_odometry(t));
    if (k % 50 == 0) {
      EXPECT_EQ(anchored.add_fix(stamp, base_truth(t)), OdometryRefinement::Fix::kAnchored);
      if (k == 0) once.add_fix(stamp, base_truth(t));
    }
    const auto a = anchored.world_T_base(stamp);
    const auto o = once.world_T_base(stamp);
    ASSERT_TRUE(a && o);
    worst_anchored =
        std::max(worst_anchored, (a->translation() - base_truth(t).translation()).norm());
    worst_once = std::max(worst_once, (o->translation() - base_truth(t).translation()).norm());
  }
  EXPECT_LT(worst_anchored, 0.03);  // one second of drift: 0.4 m at 2 % plus the heading's
  EXPECT_GT(worst_once, 0.3);       // 12 m driven on one anchor
  EXPECT_GT(anchored.stats().max_correction_m, 0.005);
  EXPECT_LT(anchored.stats().max_correction_m, 0.03);
}

TEST(OdometryRefinement, AnInconsistentFixDoesNotMoveTheAnchorUntilItPersists) {
  OdometryRefinement r({0.15, 5, 1.0, 5, 0.1});
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 0.02;
    r.add_odometry(static_cast<std::int64_t>(std::llround(t * 1e9)), drifted_odometry(t));
  }
  EXPECT_EQ(r.add_fix(0, base_truth(0)), OdometryRefinement::Fix::kAnchored);
  Eigen::Isometry3d wrong = base_truth(1);
  wrong.translation().y() += 0.5;
  EXPECT_EQ(r.add_fix(1'000'000'000, wrong), OdometryRefinement::Fix::kInconsistent);
  EXPECT_LT((r.world_T_base(1'000'000'000)->translation() - base_truth(1).translation()).norm(),
            0.02);
  wrong = base_truth(1.5);
  wrong.translation().y() += 0.5;
  EXPECT_EQ(r.add_fix(1'500'000'000, wrong), OdometryRefinement::Fix::kInconsistent);
  wrong = base_truth(2.0);
  wrong.translation().y() += 0.5;
  EXPECT_EQ(r.add_fix(2'000'000'000, wrong), OdometryRefinement::Fix::kReanchored);
  EXPECT_NEAR(r.world_T_base(3'000'000'000)->translation().y() - base_truth(3).translation().y(),
              0.5, 0.02);
  EXPECT_EQ(r.stats().inconsistent, 2U);
  EXPECT_EQ(r.stats().reanchored, 1U);
  // Outside the history, or past the newest sample by more than the hold: no pose.
  EXPECT_EQ(r.add_fix(9'000'000'000, base_truth(9)), OdometryRefinement::Fix::kNoOdometry);
  EXPECT_FALSE(r.world_T_base(4'200'000'000));
  Eigen::Isometry3d nan = base_truth(1);
  nan.translation().x() = std::nan("");
  EXPECT_EQ(r.add_fix(1'000'000'000, nan), OdometryRefinement::Fix::kMalformed);
}

}  // namespace
}  // namespace ptg::marker
