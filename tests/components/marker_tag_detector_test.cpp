// marker.tag_detector's core: AprilTag's own photos against their ground-truth corners,
// poses of tags rendered from libapriltag's bitmaps at known poses, region-of-interest tracking
// against a full scan of every frame, and bad input.
#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <string>
#include <vector>

#include "components/marker/core/tag_detector.hpp"
#include "tests/support/files.hpp"

namespace ptg::marker {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 1920, kHeight = 1080;

CameraIntrinsics fullhd() {
  CameraIntrinsics k;
  k.fx = k.fy = 1400;  // the simulator's rgb_fullhd
  k.cx = 959.5;
  k.cy = 539.5;
  k.width = kWidth;
  k.height = kHeight;
  return k;
}

std::span<const std::uint8_t> pixels(const cv::Mat& gray) {
  return {gray.data, gray.total()};
}

// ---------------------------------------------------------------------------------------------
// AprilTag's test photos: each .txt line is "id, (x y), (x y), (x y), (x y)".

struct TruthTag {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners{};
};

std::vector<TruthTag> read_truth(const fs::path& file) {
  std::ifstream in(file);
  std::vector<TruthTag> out;
  const std::regex number(R"([-+]?[0-9]*\.?[0-9]+)");
  for (std::string line; std::getline(in, line);) {
    std::vector<double> v;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number);
         it != std::sregex_iterator(); ++it) {
      v.push_back(std::stod(it->str()));
    }
    if (v.size() != 9) continue;
    TruthTag t;
    t.id = static_cast<int>(v[0]);
    for (std::size_t k = 0; k < 4; ++k) t.corners[k] = {v[1 + 2 * k], v[2 + 2 * k]};
    out.push_back(t);
  }
  return out;
}

// The largest corner distance, corners taken in the listed order (libapriltag's order: the
// files were written by AprilTag's own test from det->p).
double corner_error(const TagObservation& o, const TruthTag& t) {
  double worst = 0;
  for (std::size_t k = 0; k < 4; ++k)
    worst = std::max(worst, (o.corners_px[k] - t.corners[k]).norm());
  return worst;
}

TEST(TagDetectorRealData, AprilTagPhotosYieldTheListedTagsWithin2Px) {
  const fs::path folder = testing::shared_data() / "apriltag";
  if (!fs::is_directory(folder)) GTEST_SKIP() << folder << " is absent (../shared/data)";
  // The listed tags not matched within 2 px, by their first listed corner: one at most per image,
  // each with its reason.
  struct Miss {
    double x, y;
  };
  const std::map<std::string, Miss> documented_misses = {
      // 12 px wide at the top of the photo: libapriltag 3.3 finds no quad for it at decimate 1
      // (nor at 2).
      {"34085369442_304b6bafd9_c", {696.0, 107.9}},
      // Seen almost edge-on (about 60 x 10 px): found, but its third corner lies 2.35 px from
      // the listed one (the other three 1.6-1.7 px), along the tag's long, blurred edge.
      {"34139872896_defdb2f8d9_c", {711.3, 364.1}}};
  std::size_t images = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".jpg") continue;
    ++images;
    const std::string stem = entry.path().stem().string();
    const auto truth = read_truth(fs::path(entry.path()).replace_extension(".txt"));
    ASSERT_FALSE(truth.empty()) << stem;
    const cv::Mat gray = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << stem;

    TagDetectorConfig config;
    // Decimate 1 and no blur (libapriltag's own test settings but for decimation): the photos'
    // tags are 12-45 px wide; at decimate 2 libapriltag misses 3 of 12 and 3 of 10 in two of
    // them, and our default sigma 0.8 loses 17 of 25 in one. Hamming up to 2 and no margin
    // threshold: the ground truth lists every tag libapriltag decodes, small blurred ones too.
    config.decimate = 1;
    config.sigma = 0;
    config.max_hamming = 2;
    config.min_decision_margin = 0;
    CameraIntrinsics k;  // the photos' intrinsics are unknown; poses are not checked here
    k.fx = k.fy = 800;
    k.cx = gray.cols / 2.0;
    k.cy = gray.rows / 2.0;
    TagDetector detector(config, k);
    const auto found = detector.detect(pixels(gray), gray.cols, gray.rows);

    std::vector<bool> used(found.size(), false);
    std::size_t misses = 0;
    double worst = 0, sum = 0;
    for (const auto& t : truth) {
      std::size_t best = found.size();
      double best_error = 1e9;
      for (std::size_t i = 0; i < found.size(); ++i) {
        if (used[i] || found[i].id != t.id) continue;
        const double e = corner_error(found[i], t);
        if (e < best_error) best_error = e, best = i;
      }
      if (best == found.size() || best_error > 2.0) {
        ++misses;
        const auto doc = documented_misses.find(stem);
        const bool documented =
            doc != documented_misses.end() &&
            (t.corners[0] - Eigen::Vector2d(doc->second.x, doc->second.y)).norm() < 0.5;
        EXPECT_TRUE(documented) << stem << ": listed tag " << t.id << " at ("
                                << t.corners[0].transpose() << ") not found within 2 px";
        if (best_error < 3.0) {
          std::printf("%s: miss: tag %d at (%.1f %.1f) found %.2f px off\n", stem.c_str(), t.id,
                      t.corners[0].x(), t.corners[0].y(), best_error);
        } else {
          std::printf("%s: miss: tag %d at (%.1f %.1f) not found\n", stem.c_str(), t.id,
                      t.corners[0].x(), t.corners[0].y());
        }
        // A detection of the missed tag, only imprecise, is no false positive.
        if (best != found.size() && best_error < 3.0) used[best] = true;
        continue;
      }
      used[best] = true;
      worst = std::max(worst, best_error);
      sum += best_error;
    }
    EXPECT_LE(misses, 1U) << stem;
    const auto extra = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
    EXPECT_EQ(extra, 0U) << stem << ": tags found that the ground truth does not list";
    const std::size_t matched = truth.size() - misses;
    std::printf("%s: %zu of %zu listed tags, corner error max %.3f px mean %.3f px\n", stem.c_str(),
                matched, truth.size(), worst,
                matched > 0 ? sum / static_cast<double>(matched) : 0.0);
    RecordProperty(stem + "_max_corner_error_px", std::to_string(worst));
  }
  EXPECT_EQ(images, 3U);
}

// ---------------------------------------------------------------------------------------------
// Synthetic images: libapriltag's own tag36h11 bitmaps warped by the homography of a known pose.

struct Placed {
  int id = 3;
  Eigen::Isometry3d camera_T_tag = Eigen::Isometry3d::Identity();
};

// The bitmap of `id`: libapriltag's image has one white cell around the 8-cell black square.
cv::Mat tag_bitmap(int id, int cell_px) {
  const std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> family(tag36h11_create(),
                                                                                tag36h11_destroy);
  const std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> image(
      apriltag_to_image(family.get(), id), image_u8_destroy);
  cv::Mat small(image->height, image->width, CV_8UC1, image->buf,
                static_cast<std::size_t>(image->stride));
  cv::Mat big;
  cv::resize(small, big, {}, cell_px, cell_px, cv::INTER_NEAREST);
  return big;
}

// Renders the tags (tag frame: x right, y up, z out; the black square tag_size_m wide) onto a
// white 1920x1080 image seen by `k`.
cv::Mat render(const std::vector<Placed>& tags, double tag_size_m, const CameraIntrinsics& k) {
  constexpr int kCell = 40;
  cv::Mat out(kHeight, kWidth, CV_8UC1, cv::Scalar(255));
  for (const auto& p : tags) {
    const cv::Mat bitmap = tag_bitmap(p.id, kCell);
    const double cells = bitmap.cols / static_cast<double>(kCell);  // 10 for 36h11
    const double black = cells - 2;
    // Bitmap pixel centres (OpenCV's convention) -> tag plane (X, Y, 1), metres.
    const double s = tag_size_m / black;
    Eigen::Matrix3d a;
    a << s / kCell, 0, s * (0.5 / kCell - cells / 2),   //
        0, -s / kCell, -s * (0.5 / kCell - cells / 2),  //
        0, 0, 1;
    Eigen::Matrix3d rt;
    rt.col(0) = p.camera_T_tag.linear().col(0);
    rt.col(1) = p.camera_T_tag.linear().col(1);
    rt.col(2) = p.camera_T_tag.translation();
    Eigen::Matrix3d kk;
    kk << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1;
    const Eigen::Matrix3d h = kk * rt * a;
    cv::Matx33d m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m(i, j) = h(i, j);
    }
    cv::Mat one;
    cv::warpPerspective(bitmap, one, m, out.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                        cv::Scalar(255));
    out = cv::min(out, one);
  }
  return out;
}

// A tag facing the camera (its z towards the camera), turned by yaw about its y and pitch about
// its x, its centre at `t`.
Eigen::Isometry3d facing(const Eigen::Vector3d& t, double yaw_deg, double pitch_deg) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d toward = Eigen::Vector3d(1, -1, -1).asDiagonal();
  p.linear() = toward * Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX());
  p.translation() = t;
  return p;
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / M_PI;
}

// IPPE's two poses of a square: a tag about 25 pixels wide seen face on (as a Kinect v1's colour
// image sees the demo cube's tags at 5 m) fits both nearly equally well, and the better fit is
// not always the nearer to the truth (here 20.6 degrees off at yaw 8, the other 7.5). A large
// tag seen at an angle fits one pose only.
TEST(TagDetectorPose, ASmallTagSeenFaceOnHasTwoPosesThatFitAlike) {
  constexpr double kSize = 0.24;
  TagDetectorConfig config;
  config.tag_size_m = kSize;
  struct Case {
    double distance_m, yaw_deg;
    bool ambiguous;
  };
  for (const auto [d, yaw, ambiguous] :
       {Case{13, 0, true}, Case{13, 8, true}, Case{2, 40, false}}) {
    const Eigen::Isometry3d truth = facing({0.3, -0.2, d}, yaw, 4);
    TagDetector detector(config, fullhd());
    const auto found =
        detector.detect(pixels(render({{3, truth}}, kSize, fullhd())), kWidth, kHeight);
    ASSERT_EQ(found.size(), 1U) << d << " m, yaw " << yaw;
    const auto& o = found.front();
    const double apart = angle_deg(o.camera_T_tag.linear(), o.other_camera_T_tag.linear());
    const double error = angle_deg(o.camera_T_tag.linear(), truth.linear());
    const double other_error = angle_deg(o.other_camera_T_tag.linear(), truth.linear());
    std::printf(
        "%.0f m, yaw %.0f deg: the other pose %.1f deg away, weight %.3g; errors %.1f and "
        "%.1f deg\n",
        d, yaw, apart, o.other_pose_weight, error, other_error);
    EXPECT_EQ(detector.stats().ambiguous, ambiguous ? 1U : 0U);
    if (ambiguous) {
      EXPECT_GT(o.other_pose_weight, 0.1) << d << " m, yaw " << yaw;
      EXPECT_GT(apart, 5) << "two distinct poses";
      EXPECT_LT(std::min(error, other_error), apart) << "the truth lies near one of them";
    } else {
      EXPECT_LT(o.other_pose_weight, 1e-6) << d << " m, yaw " << yaw;
      EXPECT_LT(error, 1);
      EXPECT_GT(other_error, 30) << "the other pose is far from the truth";
    }
  }
}

TEST(TagDetectorPose, RenderedTagPoseWithin5MmAnd1DegreeFrom1To3M) {
  constexpr double kSize = 0.24;  // the demo cube's tags
  TagDetectorConfig config;
  config.tag_size_m = kSize;
  double previous_position_variance = 0;
  for (const double d : {1.0, 2.0, 3.0}) {
    const Eigen::Isometry3d truth = facing({0.12, -0.07, d}, 30, -15);
    const cv::Mat image = render({{3, truth}}, kSize, fullhd());
    TagDetector detector(config, fullhd());
    const auto found = detector.detect(pixels(image), kWidth, kHeight);
    ASSERT_EQ(found.size(), 1U) << "at " << d << " m";
    const auto& o = found.front();
    EXPECT_EQ(o.id, 3);
    EXPECT_EQ(o.hamming, 0);
    const double position_error = (o.camera_T_tag.translation() - truth.translation()).norm();
    const double rotation_error = angle_deg(o.camera_T_tag.linear(), truth.linear());
    EXPECT_LT(position_error, 0.005) << "at " << d << " m";
    EXPECT_LT(rotation_error, 1.0) << "at " << d << " m";
    EXPECT_LT(o.reprojection_error_px, 1.0) << "at " << d << " m";
    const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> cov(o.covariance.data());
    EXPECT_TRUE(cov.isApprox(cov.transpose()));
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(cov);
    EXPECT_EQ(llt.info(), Eigen::Success) << "positive definite at " << d << " m";
    const double position_variance = cov.topLeftCorner<3, 3>().trace();
    EXPECT_GT(position_variance, previous_position_variance) << "grows with distance, " << d;
    previous_position_variance = position_variance;
    std::printf(
        "%.0f m: position error %.2f mm, rotation error %.3f deg, reprojection %.3f px, "
        "position sd %.2f mm\n",
        d, position_error * 1e3, rotation_error, o.reprojection_error_px,
        std::sqrt(position_variance) * 1e3);
  }
}

// ---------------------------------------------------------------------------------------------
// Region-of-interest tracking (seed 004 section 4.0.1).

TEST(TagDetectorRoi, TracksMovingTagsLikeAFullScanAndFallsBackWhenOneJumps) {
  constexpr double kSize = 0.16;
  TagDetectorConfig tracking;
  tracking.tag_size_m = kSize;
  tracking.full_scan_every = 10;
  TagDetectorConfig every_frame = tracking;
  every_frame.full_scan_every = 1;
  TagDetector roi(tracking, fullhd()), full(every_frame, fullhd());

  // Two tags far apart, each moving a few pixels per frame: two regions.
  const auto scene = [](int frame, double jump_m) {
    const double x = 0.004 * frame;  // 2.8 px per frame at 2 m
    return std::vector<Placed>{{3, facing({-0.6 + x + jump_m, -0.1, 2.0}, 20, 0)},
                               {7, facing({0.5, 0.2 + x / 2, 2.2}, -25, 10)}};
  };
  constexpr int kFrames = 25;
  for (int f = 0; f < kFrames; ++f) {
    const cv::Mat image = render(scene(f, 0), kSize, fullhd());
    const auto a = roi.detect(pixels(image), kWidth, kHeight);
    const auto b = full.detect(pixels(image), kWidth, kHeight);
    EXPECT_EQ(roi.last_scan(), f % 10 == 0 ? Scan::kFull : Scan::kRoi) << "frame " << f;
    if (roi.last_scan() == Scan::kRoi) {
      EXPECT_EQ(roi.last_rois().size(), 2U) << "frame " << f;
    }
    ASSERT_EQ(a.size(), 2U) << "frame " << f;
    ASSERT_EQ(b.size(), 2U) << "frame " << f;
    for (const auto& o : a) {
      const auto same =
          std::find_if(b.begin(), b.end(), [&](const auto& p) { return p.id == o.id; });
      ASSERT_NE(same, b.end()) << "frame " << f << " id " << o.id;
      for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_LT((o.corners_px[k] - same->corners_px[k]).norm(), 0.5)
            << "frame " << f << " id " << o.id << " corner " << k;
      }
    }
  }
  EXPECT_EQ(roi.stats().frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(roi.stats().full_scans, 3U);  // frames 0, 10 and 20
  EXPECT_EQ(roi.stats().roi_scans, 22U);
  EXPECT_EQ(roi.stats().roi_misses, 0U);
  EXPECT_EQ(full.stats().full_scans, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(full.stats().roi_scans, 0U);

  // Tag 3 jumps 0.9 m (about 630 px), out of its region: the fallback finds it in this frame.
  const cv::Mat jumped = render(scene(kFrames, 0.9), kSize, fullhd());
  const auto after = roi.detect(pixels(jumped), kWidth, kHeight);
  EXPECT_EQ(roi.last_scan(), Scan::kRoiThenFull);
  EXPECT_EQ(roi.stats().roi_misses, 1U);
  EXPECT_EQ(roi.stats().full_scans, 4U);
  ASSERT_EQ(after.size(), 2U);
  const auto tag3 =
      std::find_if(after.begin(), after.end(), [](const auto& o) { return o.id == 3; });
  ASSERT_NE(tag3, after.end());
  EXPECT_NEAR(tag3->camera_T_tag.translation().x(), -0.6 + 0.004 * kFrames + 0.9, 0.01);

  // And the next frame searches around the new places again.
  roi.detect(pixels(jumped), kWidth, kHeight);
  EXPECT_EQ(roi.last_scan(), Scan::kRoi);

  // Gone from the image: the regions find nothing, the full scan neither, then full scans only.
  const cv::Mat empty(kHeight, kWidth, CV_8UC1, cv::Scalar(255));
  EXPECT_TRUE(roi.detect(pixels(empty), kWidth, kHeight).empty());
  EXPECT_EQ(roi.last_scan(), Scan::kRoiThenFull);
  EXPECT_TRUE(roi.detect(pixels(empty), kWidth, kHeight).empty());
  EXPECT_EQ(roi.last_scan(), Scan::kFull);
}

// libapriltag blurs in place the image it does not decimate: the caller's must stay as it was.
TEST(TagDetectorInput, LeavesTheCallersImageUntouchedAtAnyDecimation) {
  const cv::Mat image = render({{3, facing({0, 0, 1.5}, 10, 5)}}, 0.16, fullhd());
  for (const float decimate : {1.0F, 2.0F}) {
    TagDetectorConfig config;
    config.tag_size_m = 0.16;
    config.decimate = decimate;
    config.sigma = 0.8;
    TagDetector detector(config, fullhd());
    const cv::Mat copy = image.clone();
    for (int f = 0; f < 2; ++f) {  // a full scan, then a region of interest
      EXPECT_EQ(detector.detect(pixels(copy), kWidth, kHeight).size(), 1U) << decimate;
    }
    EXPECT_EQ(detector.last_scan(), Scan::kRoi);
    EXPECT_EQ(cv::norm(image, copy, cv::NORM_INF), 0) << "decimate " << decimate;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input.

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

TEST(TagDetectorBadInput, WrongImageSizeThrowsNamingTheSizes) {
  TagDetector detector(TagDetectorConfig{}, fullhd());
  const std::vector<std::uint8_t> small(std::size_t{640} * 480, 255);
  const auto m = message_of([&] { detector.detect(small, 640, 481); });
  EXPECT_NE(m.find("307200 bytes for 640x481"), std::string::npos) << m;
  // The right byte count for another size than the intrinsics'.
  const auto other = message_of([&] { detector.detect(small, 640, 480); });
  EXPECT_NE(other.find("640x480 but the intrinsics are for 1920x1080"), std::string::npos) << other;
  EXPECT_NE(message_of([&] { detector.detect({}, 0, 0); }).find("0x0"), std::string::npos);
  EXPECT_EQ(detector.stats().frames, 0U);
}

TEST(TagDetectorBadInput, BadConfigFieldsThrowNamingTheField) {
  const auto with = [](auto change) {
    TagDetectorConfig c;
    change(c);
    return message_of([&] { TagDetector d(c, fullhd()); });
  };
  EXPECT_NE(with([](auto& c) { c.tag_size_m = 0; }).find("tag_size_m"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.decimate = 2.5F; }).find("decimate"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.decimate = 0.5F; }).find("decimate"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.threads = 0; }).find("threads"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.sigma = std::nan(""); }).find("sigma"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.full_scan_every = 0; }).find("full_scan_every"),
            std::string::npos);
  EXPECT_NE(with([](auto& c) { c.roi_margin = -1; }).find("roi_margin"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.max_hamming = 3; }).find("max_hamming"), std::string::npos);
  EXPECT_NE(with([](auto& c) { c.min_decision_margin = -1; }).find("min_decision_margin"),
            std::string::npos);
  // Every problem at once, not the first only.
  const auto both = with([](auto& c) {
    c.threads = 0;
    c.max_hamming = -1;
  });
  EXPECT_NE(both.find("threads"), std::string::npos) << both;
  EXPECT_NE(both.find("max_hamming"), std::string::npos) << both;
  EXPECT_TRUE(TagDetectorConfig{}.problems().empty());
  EXPECT_NO_THROW(with([](auto& c) { c.decimate = 1.5F; }));
}

TEST(TagDetectorBadInput, InvalidIntrinsicsThrowAtConstruction) {
  auto k = fullhd();
  k.fx = 0;
  EXPECT_FALSE(k.valid());
  const auto m = message_of([&] { TagDetector d(TagDetectorConfig{}, k); });
  EXPECT_NE(m.find("intrinsics fx must be > 0"), std::string::npos) << m;
  k = fullhd();
  k.fy = -3;
  EXPECT_NE(message_of([&] { TagDetector d(TagDetectorConfig{}, k); }).find("fy"),
            std::string::npos);
  k = fullhd();
  k.distortion[1] = std::numeric_limits<double>::infinity();
  EXPECT_NE(message_of([&] { TagDetector d(TagDetectorConfig{}, k); }).find("distortion"),
            std::string::npos);
  k = fullhd();
  k.height = 0;
  EXPECT_NE(message_of([&] { TagDetector d(TagDetectorConfig{}, k); }).find("width and height"),
            std::string::npos);
  EXPECT_TRUE(fullhd().valid());
}

// The component hands over the camera's rgb8 (or bgr8) frame: only the searched pixels are turned
// gray, and the tags are those of the gray frame, in full scans and in regions of interest.
TEST(TagDetectorColour, RgbAndBgrFramesGiveTheTagsOfTheirGrayFrame) {
  constexpr double kSize = 0.16;
  TagDetectorConfig config;
  config.tag_size_m = kSize;
  TagDetector on_gray(config, fullhd()), on_rgb(config, fullhd()), on_bgr(config, fullhd());
  for (int f = 0; f < 3; ++f) {
    const cv::Mat gray =
        render({{5, facing({-0.3 + 0.004 * f, 0.1, 2.0}, 15, 5)}}, kSize, fullhd());
    std::vector<std::uint8_t> rgb(3 * static_cast<std::size_t>(kWidth) * kHeight);
    std::vector<std::uint8_t> bgr(rgb.size());
    const auto* g = gray.ptr<std::uint8_t>(0);
    for (std::size_t i = 0; i < static_cast<std::size_t>(kWidth) * kHeight; ++i) {
      // A colour that rgb_to_gray turns into the gray value, told apart from its bgr twin.
      rgb[3 * i] = g[i];
      rgb[3 * i + 1] = g[i];
      rgb[3 * i + 2] = g[i];
      bgr[3 * i] = g[i];
      bgr[3 * i + 1] = g[i];
      bgr[3 * i + 2] = g[i];
    }
    const auto a = on_gray.detect(pixels(gray), kWidth, kHeight);
    const auto b = on_rgb.detect(ImageView{rgb, kWidth, kHeight, 3 * kWidth, PixelFormat::kRgb8});
    const auto c = on_bgr.detect(ImageView{bgr, kWidth, kHeight, 3 * kWidth, PixelFormat::kBgr8});
    EXPECT_EQ(on_rgb.last_scan(), f == 0 ? Scan::kFull : Scan::kRoi);
    ASSERT_EQ(a.size(), 1U);
    ASSERT_EQ(b.size(), 1U);
    ASSERT_EQ(c.size(), 1U);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_LT((a[0].corners_px[k] - b[0].corners_px[k]).norm(), 1e-9) << f;
      EXPECT_LT((a[0].corners_px[k] - c[0].corners_px[k]).norm(), 1e-9) << f;
    }
  }
  // A stride or a buffer that cannot hold the frame.
  std::vector<std::uint8_t> small(3 * 100);
  EXPECT_NE(message_of([&] {
              on_rgb.detect(ImageView{small, kWidth, kHeight, 3 * kWidth, PixelFormat::kRgb8});
            }).find("do not hold 1920x1080"),
            std::string::npos);
  EXPECT_THROW(on_rgb.detect(ImageView{small, 100, 1, 50, PixelFormat::kRgb8}),
               std::invalid_argument);
}

TEST(TagDetectorGray, Bt601IntegerWeights) {
  const std::vector<std::uint8_t> rgb = {255, 255, 255, 0, 0, 0,   255, 0,  0,
                                         0,   255, 0,   0, 0, 255, 10,  20, 30};
  std::vector<std::uint8_t> gray(6);
  rgb_to_gray(rgb, 3, 2, gray);
  EXPECT_EQ(gray, (std::vector<std::uint8_t>{255, 0, 77, 149, 29, 18}));
  std::vector<std::uint8_t> short_gray(5);
  EXPECT_NE(message_of([&] { rgb_to_gray(rgb, 3, 2, short_gray); }).find("3x2"), std::string::npos);
}

}  // namespace
}  // namespace ptg::marker
