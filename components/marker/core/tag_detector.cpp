#include "components/marker/core/tag_detector.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/zarray.h>
#include <apriltag/tag36h11.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ptg::marker {
namespace {

// OpenCV's rotation vector and translation as camera_T_tag.
Eigen::Isometry3d isometry_of(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Matx33d rotation;
  cv::Rodrigues(rvec, rotation);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) out.linear()(i, k) = rotation(i, k);
    out.translation()(i) = tvec.at<double>(i);
  }
  return out;
}

bool finite(double v) {
  return std::isfinite(v);
}

std::string join(const std::vector<std::string>& lines, const std::string& prefix) {
  std::string out = prefix;
  for (std::size_t i = 0; i < lines.size(); ++i) out += (i == 0 ? "" : "; ") + lines[i];
  return out;
}

// libapriltag's C objects, each released by its own destroy function.
struct DetectorDeleter {
  void operator()(apriltag_detector_t* d) const { apriltag_detector_destroy(d); }
};
struct FamilyDeleter {
  void operator()(apriltag_family_t* f) const { tag36h11_destroy(f); }
};
struct DetectionsDeleter {
  // Frees the array and every detection in it (apriltag.h).
  void operator()(zarray_t* z) const { apriltag_detections_destroy(z); }
};
using DetectorPtr = std::unique_ptr<apriltag_detector_t, DetectorDeleter>;
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;
using DetectionsPtr = std::unique_ptr<zarray_t, DetectionsDeleter>;

// ITU-R BT.601 integer weights (77, 150, 29) / 256, rounded: one row of rgb (or bgr) pixels.
// 16-bit sums (at most 255 * 256 + 128) and an AVX2 clone let the compiler vectorise the
// interleaved loads: 0.4 ms a FullHD frame against 1.5 ms (the baseline x86-64 build cannot
// shuffle bytes); CPUs without AVX2 run the default clone.
__attribute__((target_clones("avx2", "default"))) void gray_row(const std::uint8_t* in, int n,
                                                                bool bgr, std::uint8_t* out) {
  const std::uint16_t wr = bgr ? 29 : 77, wb = bgr ? 77 : 29;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::uint16_t r = in[3 * i], g = in[3 * i + 1], b = in[3 * i + 2];
    out[i] =
        static_cast<std::uint8_t>(static_cast<std::uint16_t>(wr * r + 150 * g + wb * b + 128) >> 8);
  }
}

// libapriltag's decimation and its 4x4 threshold tiles see the same pixels in a crop as in the
// full frame when the crop starts on a multiple of both: the ROI then finds the same corners.
int crop_alignment(float decimate) {
  if (decimate == 1.5F) return 12;  // 3 pixels become 2 (image_u8_decimate)
  return 4 * std::max(1, static_cast<int>(decimate));
}

bool overlap(const PixelRect& a, const PixelRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

}  // namespace

bool CameraIntrinsics::valid() const {
  return problems().empty();
}

std::vector<std::string> CameraIntrinsics::problems() const {
  std::vector<std::string> p;
  const auto positive = [&](const char* name, double v) {
    if (!(finite(v) && v > 0)) {
      std::ostringstream s;
      s << name << " must be > 0 (got " << v << ")";
      p.push_back(s.str());
    }
  };
  positive("fx", fx);
  positive("fy", fy);
  if (!finite(cx)) p.emplace_back("cx must be finite");
  if (!finite(cy)) p.emplace_back("cy must be finite");
  if (!std::all_of(distortion.begin(), distortion.end(), finite)) {
    p.emplace_back("distortion must be finite");
  }
  if (width < 0 || height < 0 || (width == 0) != (height == 0)) {
    p.emplace_back("width and height must both be 0 (unknown) or both > 0 (got " +
                   std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  return p;
}

std::vector<std::string> TagDetectorConfig::problems() const {
  std::vector<std::string> p;
  const auto bad = [&](const char* field, const std::string& rule, auto value) {
    std::ostringstream s;
    s << field << " " << rule << " (got " << value << ")";
    p.push_back(s.str());
  };
  if (!(finite(tag_size_m) && tag_size_m > 0)) bad("tag_size_m", "must be > 0", tag_size_m);
  const bool integer = decimate == std::floor(decimate);
  if (!(std::isfinite(decimate) && decimate >= 1 && decimate <= 8 &&
        (integer || decimate == 1.5F))) {
    bad("decimate", "must be 1, 1.5 or an integer up to 8 (libapriltag's quad_decimate)", decimate);
  }
  if (threads < 1 || threads > 64) bad("threads", "must be in [1, 64]", threads);
  if (!(finite(sigma) && sigma >= 0)) bad("sigma", "must be >= 0", sigma);
  if (full_scan_every < 1) bad("full_scan_every", "must be >= 1", full_scan_every);
  if (!(finite(roi_margin) && roi_margin >= 0)) bad("roi_margin", "must be >= 0", roi_margin);
  if (min_roi_margin_px < 0) bad("min_roi_margin_px", "must be >= 0", min_roi_margin_px);
  if (max_hamming < 0 || max_hamming > 2) {
    bad("max_hamming", "must be in [0, 2] (libapriltag corrects at most 2 bits)", max_hamming);
  }
  if (!(std::isfinite(min_decision_margin) && min_decision_margin >= 0)) {
    bad("min_decision_margin", "must be >= 0", min_decision_margin);
  }
  return p;
}

struct TagDetector::Impl {
  TagDetectorConfig config;
  CameraIntrinsics intrinsics;
  FamilyPtr family;
  DetectorPtr detector;
  cv::Matx33d camera_matrix;
  cv::Mat distortion;
  std::vector<cv::Point3d> object_points;
  TagDetectorStats stats;
  Scan last_scan = Scan::kNone;
  std::vector<PixelRect> last_rois;
  std::vector<TagObservation> previous;  // the last frame's accepted tags
  std::uint64_t frames_since_full = 0;

  std::vector<std::uint8_t> scratch;  // a crop's copy, when libapriltag would write into it

  // libapriltag on the rectangle `r` of the caller's image, corners back in full-image pixels.
  // A gray image is read in place (image_u8_t's buf at the crop's first pixel, the image's
  // stride); a colour one has just the crop turned gray.
  std::vector<TagObservation> scan(const ImageView& view, const PixelRect& r) {
    const std::uint8_t* first = nullptr;
    int stride = 0;
    // apriltag_detector_detect blurs its quad image in place, and that image is the caller's
    // own when it does not decimate (apriltag.c: quad_im = im_orig): then a copy too.
    if (view.format != PixelFormat::kGray8 || (config.decimate == 1 && config.sigma > 0)) {
      scratch.resize(static_cast<std::size_t>(r.width()) * static_cast<std::size_t>(r.height()));
      for (int y = 0; y < r.height(); ++y) {
        const std::uint8_t* row =
            view.data.data() + (static_cast<std::size_t>(r.y0 + y)) * view.stride;
        std::uint8_t* out = scratch.data() + static_cast<std::ptrdiff_t>(y) * r.width();
        if (view.format == PixelFormat::kGray8) {
          std::copy_n(row + r.x0, r.width(), out);
        } else {
          gray_row(row + 3 * static_cast<std::ptrdiff_t>(r.x0), r.width(),
                   view.format == PixelFormat::kBgr8, out);
        }
      }
      first = scratch.data();
      stride = r.width();
    } else {
      first = view.data.data() + static_cast<std::size_t>(r.y0) * view.stride + r.x0;
      stride = static_cast<int>(view.stride);
    }
    // Otherwise libapriltag only reads it (it decimates into a new image first), but its C API
    // takes a non-const pointer.
    image_u8_t image{
        r.width(), r.height(), stride,
        const_cast<std::uint8_t*>(first)};  // NOLINT(cppcoreguidelines-pro-type-const-cast)
    const DetectionsPtr detections(apriltag_detector_detect(detector.get(), &image));
    std::vector<TagObservation> out;
    for (int i = 0; i < zarray_size(detections.get()); ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(detections.get(), i, &d);
      if (d->hamming > config.max_hamming) {
        ++stats.rejected_hamming;
        continue;
      }
      if (d->decision_margin < config.min_decision_margin) {
        ++stats.rejected_margin;
        continue;
      }
      TagObservation t;
      t.id = d->id;
      t.hamming = d->hamming;
      t.decision_margin = d->decision_margin;
      for (std::size_t k = 0; k < 4; ++k) {
        t.corners_px[k] = Eigen::Vector2d(d->p[k][0] + r.x0, d->p[k][1] + r.y0);
      }
      t.centre_px = Eigen::Vector2d(d->c[0] + r.x0, d->c[1] + r.y0);
      out.push_back(t);
    }
    return out;
  }

  void estimate_pose(TagObservation& t) const {
    // libapriltag's p[0..3] are bottom-left, bottom-right, top-right, top-left; IPPE_SQUARE's
    // object points are top-left, top-right, bottom-right, bottom-left with y up (calib3d.hpp),
    // so z comes out of the tag.
    const std::vector<cv::Point2d> image = {{t.corners_px[3].x(), t.corners_px[3].y()},
                                            {t.corners_px[2].x(), t.corners_px[2].y()},
                                            {t.corners_px[1].x(), t.corners_px[1].y()},
                                            {t.corners_px[0].x(), t.corners_px[0].y()}};
    // IPPE gives both poses that fit a square's homography. A small or frontal tag fits both
    // almost equally well (the pose ambiguity of planar targets): the better fit is then not
    // always the true one.
    std::vector<cv::Mat> rvecs, tvecs;
    cv::solvePnPGeneric(object_points, image, camera_matrix, distortion, rvecs, tvecs, false,
                        cv::SOLVEPNP_IPPE_SQUARE);
    // IPPE is exact on the homography, not the reprojection minimiser; a few Levenberg-Marquardt
    // steps make the residuals (and so the covariance below) those of the maximum likelihood.
    std::vector<double> squared(rvecs.size(), 0);  // sum over the 8 coordinates
    std::vector<cv::Mat> jacobians(rvecs.size());  // 8 x (3 rvec, 3 tvec, 2 focal, 2 centre, ...)
    for (std::size_t k = 0; k < rvecs.size(); ++k) {
      cv::solvePnPRefineLM(object_points, image, camera_matrix, distortion, rvecs[k], tvecs[k]);
      std::vector<cv::Point2d> projected;
      cv::projectPoints(object_points, rvecs[k], tvecs[k], camera_matrix, distortion, projected,
                        jacobians[k]);
      for (std::size_t c = 0; c < 4; ++c) {
        const cv::Point2d e = projected[c] - image[c];
        squared[k] += e.dot(e);
      }
    }
    const std::size_t best =
        rvecs.size() > 1 && squared[1] < squared[0] ? std::size_t{1} : std::size_t{0};
    const cv::Mat& jacobian = jacobians[best];
    t.reprojection_error_px = std::sqrt(squared[best] / 4);
    t.camera_T_tag = isometry_of(rvecs[best], tvecs[best]);

    // Gauss-Newton covariance of the pose from the corners' pixel noise, ordered (t, r).
    Eigen::Matrix<double, 8, 6> j;
    for (int row = 0; row < 8; ++row) {
      for (int c = 0; c < 3; ++c) {
        j(row, c) = jacobian.at<double>(row, 3 + c);
        j(row, 3 + c) = jacobian.at<double>(row, c);
      }
    }
    const double sigma = std::max(0.5, t.reprojection_error_px);
    const Eigen::Matrix<double, 6, 6> information = j.transpose() * j;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(information);
    Eigen::Matrix<double, 6, 6> cov;
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() &&
        ldlt.vectorD().minCoeff() > 1e-12 * ldlt.vectorD().maxCoeff()) {
      cov = sigma * sigma * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
    } else {
      // A degenerate view (the tag edge-on): the pose says nothing; a huge but finite variance
      // lets a Kalman filter ignore it without NaNs.
      cov = Eigen::Matrix<double, 6, 6>::Identity() * 1e6;
    }
    t.other_camera_T_tag = t.camera_T_tag;
    t.other_pose_weight = 0;
    if (rvecs.size() > 1) {
      // The two poses' likelihoods under Gaussian corner noise of `sigma` per coordinate. Not
      // folded into the covariance: on lab_mobile_robot, where every tag is ambiguous, adding
      // the other pose's second moment let more flipped views into the fusion (components/marker
      // README, "Ambiguous poses").
      const std::size_t other = 1 - best;
      t.other_camera_T_tag = isometry_of(rvecs[other], tvecs[other]);
      const double log_ratio = (squared[other] - squared[best]) / (2 * sigma * sigma);
      t.other_pose_weight = 1 / (1 + std::exp(std::min(log_ratio, 700.0)));
    }
    // Symmetric to the last bit, row-major.
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(t.covariance.data()) =
        0.5 * (cov + cov.transpose());
  }

  // The decimation at which the smallest of the last tags is still about 160 px of quad image
  // (an integer, as libapriltag's decimation needs; never below the configured one, at most 8).
  float near_decimation() const {
    double side = 1e9;
    for (const auto& t : previous) {
      side = std::min(side, (t.corners_px[0] - t.corners_px[2]).norm() / std::sqrt(2.0));
    }
    const double wanted = std::floor(side / 160);
    return static_cast<float>(std::clamp(wanted, static_cast<double>(config.decimate), 8.0));
  }

  // One rectangle per cluster of previous tags: each tag's box grown by the margin, boxes that
  // overlap merged, clamped to the image and aligned to libapriltag's grid.
  std::vector<PixelRect> regions(int width, int height) const {
    std::vector<PixelRect> rects;
    for (const auto& t : previous) {
      double x0 = t.corners_px[0].x(), x1 = x0, y0 = t.corners_px[0].y(), y1 = y0;
      for (const auto& c : t.corners_px) {
        x0 = std::min(x0, c.x());
        x1 = std::max(x1, c.x());
        y0 = std::min(y0, c.y());
        y1 = std::max(y1, c.y());
      }
      const double m = std::max(static_cast<double>(config.min_roi_margin_px),
                                config.roi_margin * std::max(x1 - x0, y1 - y0));
      rects.push_back({static_cast<int>(std::floor(x0 - m)), static_cast<int>(std::floor(y0 - m)),
                       static_cast<int>(std::ceil(x1 + m)), static_cast<int>(std::ceil(y1 + m))});
    }
    for (bool merged = true; merged;) {
      merged = false;
      for (std::size_t a = 0; a < rects.size() && !merged; ++a) {
        for (std::size_t b = a + 1; b < rects.size() && !merged; ++b) {
          if (overlap(rects[a], rects[b])) {
            rects[a] = unite(rects[a], rects[b]);
            rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(b));
            merged = true;
          }
        }
      }
    }
    const int align = crop_alignment(config.decimate);
    std::vector<PixelRect> out;
    for (auto r : rects) {
      r.x0 = std::max(0, r.x0) / align * align;
      r.y0 = std::max(0, r.y0) / align * align;
      r.x1 = std::min(width, (std::min(width, r.x1) + align - 1) / align * align);
      r.y1 = std::min(height, (std::min(height, r.y1) + align - 1) / align * align);
      if (r.width() > 0 && r.height() > 0) out.push_back(r);
    }
    return out;
  }
};

TagDetector::TagDetector(const TagDetectorConfig& config, const CameraIntrinsics& intrinsics) {
  auto problems = config.problems();
  for (const auto& p : intrinsics.problems()) problems.push_back("intrinsics " + p);
  if (!problems.empty()) throw std::invalid_argument(join(problems, "tag detector: "));

  impl_ = std::make_unique<Impl>();
  auto& m = *impl_;
  m.config = config;
  m.intrinsics = intrinsics;
  m.family.reset(tag36h11_create());
  m.detector.reset(apriltag_detector_create());
  if (!m.family || !m.detector) throw std::runtime_error("tag detector: libapriltag out of memory");
  // Decoding with 2 corrected bits is libapriltag's own default (apriltag_detector_add_family);
  // max_hamming then filters, so that the rejections are counted rather than unseen.
  apriltag_detector_add_family_bits(m.detector.get(), m.family.get(), 2);
  m.detector->quad_decimate = config.decimate;
  m.detector->quad_sigma = static_cast<float>(config.sigma);
  m.detector->nthreads = config.threads;
  m.detector->refine_edges = config.refine_edges;
  m.camera_matrix =
      cv::Matx33d(intrinsics.fx, 0, intrinsics.cx, 0, intrinsics.fy, intrinsics.cy, 0, 0, 1);
  m.distortion = cv::Mat(static_cast<int>(intrinsics.distortion.size()), 1, CV_64F);
  std::copy(intrinsics.distortion.begin(), intrinsics.distortion.end(), m.distortion.ptr<double>());
  const double h = config.tag_size_m / 2;
  m.object_points = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

std::vector<TagObservation> TagDetector::detect(std::span<const std::uint8_t> gray, int width,
                                                int height) {
  if (width <= 0 || height <= 0 ||
      gray.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("tag detector: gray image of " + std::to_string(gray.size()) +
                                " bytes for " + std::to_string(width) + "x" +
                                std::to_string(height) + " (expected width * height)");
  }
  return detect(
      ImageView{gray, width, height, static_cast<std::size_t>(width), PixelFormat::kGray8});
}

std::vector<TagObservation> TagDetector::detect(const ImageView& view) {
  auto& m = *impl_;
  const int width = view.width, height = view.height;
  const std::size_t channels = view.format == PixelFormat::kGray8 ? 1 : 3;
  if (width <= 0 || height <= 0 || view.stride < static_cast<std::size_t>(width) * channels ||
      view.data.size() < view.stride * static_cast<std::size_t>(height - 1) +
                             static_cast<std::size_t>(width) * channels) {
    throw std::invalid_argument(
        "tag detector: " + std::to_string(view.data.size()) + " bytes with a stride of " +
        std::to_string(view.stride) + " do not hold " + std::to_string(width) + "x" +
        std::to_string(height) + " pixels of " + std::to_string(channels) + " byte(s)");
  }
  if (m.intrinsics.width != 0 && (width != m.intrinsics.width || height != m.intrinsics.height)) {
    throw std::invalid_argument("tag detector: image " + std::to_string(width) + "x" +
                                std::to_string(height) + " but the intrinsics are for " +
                                std::to_string(m.intrinsics.width) + "x" +
                                std::to_string(m.intrinsics.height));
  }
  ++m.stats.frames;
  m.last_rois.clear();
  const PixelRect whole{0, 0, width, height};
  std::vector<TagObservation> found;

  // Seed 004 section 4.0.1: around the last tags first; the whole frame when there were none,
  // at regular intervals (a new tag elsewhere), or when the regions found fewer (one left them).
  const bool periodic =
      m.frames_since_full + 1 >= static_cast<std::uint64_t>(m.config.full_scan_every);
  bool full = m.previous.empty() || periodic;
  bool near = false;  // a full scan only because the last tags fill most of the frame
  if (!full) {
    m.last_rois = m.regions(width, height);
    std::int64_t area = 0;
    for (const auto& r : m.last_rois) area += static_cast<std::int64_t>(r.width()) * r.height();
    // Regions covering most of the frame save nothing over one full scan.
    if (m.last_rois.empty() || area * 10 > static_cast<std::int64_t>(width) * height * 6) {
      m.last_rois.clear();
      full = true;
      near = !m.previous.empty();
    }
  }
  if (!full) {
    ++m.stats.roi_scans;
    m.last_scan = Scan::kRoi;
    for (const auto& r : m.last_rois) {
      auto tags = m.scan(view, r);
      found.insert(found.end(), tags.begin(), tags.end());
    }
    if (found.size() < m.previous.size()) {
      ++m.stats.roi_misses;
      m.last_scan = Scan::kRoiThenFull;
      full = true;
    } else {
      ++m.frames_since_full;
    }
  } else {
    m.last_scan = Scan::kFull;
  }
  if (full) {
    ++m.stats.full_scans;
    m.frames_since_full = 0;
    // Tags that fill most of the frame are found as well with a coarser quad decimation (the
    // edges are refined on the full image): a tag a robot brings close costs little. The
    // periodic scans keep the configured one, for the small tags far away.
    const float saved = m.detector->quad_decimate;
    if (near) m.detector->quad_decimate = m.near_decimation();
    found = m.scan(view, whole);
    m.detector->quad_decimate = saved;
  }
  for (auto& t : found) m.estimate_pose(t);
  m.previous = found;
  m.stats.tags += found.size();
  m.stats.ambiguous += static_cast<std::uint64_t>(std::count_if(
      found.begin(), found.end(),
      [](const TagObservation& t) { return t.other_pose_weight > kAmbiguousPoseWeight; }));
  return found;
}

void TagDetector::reset() {
  impl_->previous.clear();
  impl_->frames_since_full = 0;
}

const TagDetectorStats& TagDetector::stats() const {
  return impl_->stats;
}
Scan TagDetector::last_scan() const {
  return impl_->last_scan;
}
const std::vector<PixelRect>& TagDetector::last_rois() const {
  return impl_->last_rois;
}
const TagDetectorConfig& TagDetector::config() const {
  return impl_->config;
}

void rgb_to_gray(std::span<const std::uint8_t> rgb, int width, int height,
                 std::span<std::uint8_t> gray) {
  const std::size_t n = width > 0 && height > 0
                            ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height)
                            : 0;
  if (n == 0 || rgb.size() != 3 * n || gray.size() != n) {
    throw std::invalid_argument("rgb_to_gray: " + std::to_string(rgb.size()) + " rgb bytes and " +
                                std::to_string(gray.size()) + " gray bytes for " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  gray_row(rgb.data(), static_cast<int>(n), false, gray.data());
}

}  // namespace ptg::marker
