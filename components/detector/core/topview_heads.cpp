#include "components/detector/core/topview_heads.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace ptg::detection {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kReferenceArea = 320.0 * 240.0;

void require(std::vector<std::string>& problems, bool ok, const std::string& text) {
  if (!ok) problems.push_back(text);
}

// Calls f(q) for each 8-neighbour q of pixel (x, y) inside a w x h image.
template <class F>
inline void for_neighbours(int w, int h, int x, int y, F&& f) {
  const int p = y * w + x;
  const bool left = x > 0, right = x < w - 1;
  if (y > 0) {
    if (left) f(p - w - 1);
    f(p - w);
    if (right) f(p - w + 1);
  }
  if (left) f(p - 1);
  if (right) f(p + 1);
  if (y < h - 1) {
    if (left) f(p + w - 1);
    f(p + w);
    if (right) f(p + w + 1);
  }
}

// A depth measurement: positive and finite (NaN fails both comparisons).
bool measured(float z) {
  return z > 0.0f && z <= std::numeric_limits<float>::max();
}

// Largest eigenvalue of the symmetric 2 x 2 matrix [[a, b], [b, c]] and the smallest.
std::pair<double, double> eigen2(double a, double b, double c) {
  const double mean = 0.5 * (a + c);
  const double r = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  return {mean + r, mean - r};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Kinect disparity.

double kinect_disparity_to_metres(std::uint16_t raw) {
  if (raw >= kKinectInvalidDisparity) return std::numeric_limits<double>::quiet_NaN();
  const double denom = kKinectDisparityOffset - static_cast<double>(raw);
  if (denom <= 0) return std::numeric_limits<double>::quiet_NaN();
  return 8.0 * kKinectBaselineM * kKinectFocalPx / denom;
}

double kinect_disparity_to_metres_empirical(std::uint16_t raw) {
  if (raw >= kKinectInvalidDisparity) return std::numeric_limits<double>::quiet_NaN();
  const double z = 0.1236 * std::tan(static_cast<double>(raw) / 2842.5 + 1.1863);
  return std::isfinite(z) && z > 0 ? z : std::numeric_limits<double>::quiet_NaN();
}

DepthFrame depth_frame_from_kinect_disparity(int width, int height,
                                             const std::vector<std::uint16_t>& raw, double fx,
                                             double fy, double cx, double cy) {
  static const std::array<float, 2048> table = [] {
    std::array<float, 2048> t{};
    for (std::size_t i = 0; i < t.size(); ++i) {
      t[i] = static_cast<float>(kinect_disparity_to_metres(static_cast<std::uint16_t>(i)));
    }
    return t;
  }();
  DepthFrame f;
  f.width = width;
  f.height = height;
  f.fx = fx;
  f.fy = fy;
  f.cx = cx;
  f.cy = cy;
  f.metres.resize(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    f.metres[i] = raw[i] < table.size() ? table[raw[i]] : kNaN;
  }
  return f;
}

// ---------------------------------------------------------------------------------------------
// Configuration.

std::vector<std::string> TopviewConfig::problems() const {
  std::vector<std::string> p;
  require(p, work_width >= 16, "work_width must be >= 16 px");
  require(p, work_height >= 16, "work_height must be >= 16 px");
  require(p, std::isfinite(h_m) && h_m > 0, "h_m must be > 0 m");
  require(p, std::isfinite(min_height_m) && min_height_m >= 0, "min_height_m must be >= 0 m");
  require(p, std::isfinite(max_height_m) && max_height_m > min_height_m,
          "max_height_m must be > min_height_m (m)");
  require(p, std::isfinite(min_area_px) && min_area_px >= 1, "min_area_px must be >= 1 px");
  require(p, std::isfinite(min_aspect) && min_aspect >= 0 && min_aspect <= 1,
          "min_aspect must be in [0, 1]");
  require(p, std::isfinite(max_width_m) && max_width_m >= 0,
          "max_width_m must be >= 0 m (0: no limit)");
  return p;
}

double TopviewConfig::min_area_for(int w, int h) const {
  return min_area_px * static_cast<double>(w) * static_cast<double>(h) / kReferenceArea;
}

// ---------------------------------------------------------------------------------------------
// Morphology.

namespace topview {

std::size_t Morphology::fill_invalid(int w, int h, std::vector<float>& image,
                                     std::vector<std::uint8_t>& valid) {
  const int n = w * h;
  constexpr int kFar = std::numeric_limits<int>::max() / 2;
  dist_.resize(static_cast<std::size_t>(n));
  int invalid = 0;
  for (int p = 0; p < n; ++p) {
    const bool ok = valid[static_cast<std::size_t>(p)] != 0;
    dist_[static_cast<std::size_t>(p)] = ok ? 0 : kFar;
    invalid += ok ? 0 : 1;
  }
  if (invalid == 0) return 0;
  if (invalid == n) {
    std::fill(image.begin(), image.begin() + n, 0.0f);
    return 0;
  }
  int* d = dist_.data();
  // Two-pass chamfer distance transform, 3 x 3 mask, unit weights: the chessboard distance.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int p = y * w + x;
      if (d[p] == 0) continue;
      int v = d[p];
      if (x > 0) v = std::min(v, d[p - 1] + 1);
      if (y > 0) {
        if (x > 0) v = std::min(v, d[p - w - 1] + 1);
        v = std::min(v, d[p - w] + 1);
        if (x < w - 1) v = std::min(v, d[p - w + 1] + 1);
      }
      d[p] = v;
    }
  }
  int max_d = 0;
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) {
      const int p = y * w + x;
      if (d[p] == 0) continue;
      int v = d[p];
      if (x < w - 1) v = std::min(v, d[p + 1] + 1);
      if (y < h - 1) {
        if (x > 0) v = std::min(v, d[p + w - 1] + 1);
        v = std::min(v, d[p + w] + 1);
        if (x < w - 1) v = std::min(v, d[p + w + 1] + 1);
      }
      d[p] = v;
      max_d = std::max(max_d, v);
    }
  }
  // Counting sort of the invalid pixels by distance.
  bucket_.assign(static_cast<std::size_t>(max_d) + 2, 0);
  for (int p = 0; p < n; ++p) {
    if (d[p] > 0) ++bucket_[static_cast<std::size_t>(d[p]) + 1];
  }
  for (std::size_t k = 1; k < bucket_.size(); ++k) bucket_[k] += bucket_[k - 1];
  order_.resize(static_cast<std::size_t>(invalid));
  for (int p = 0; p < n; ++p) {
    if (d[p] > 0) order_[static_cast<std::size_t>(bucket_[static_cast<std::size_t>(d[p])]++)] = p;
  }
  // Ascending distance: each pixel takes the maximum of its neighbours one layer (or more)
  // nearer to the valid pixels, all final by then. Pixels of one layer never read each other,
  // so their order does not matter.
  float* img = image.data();
  for (const int p : order_) {
    const int k = d[p];
    float v = -std::numeric_limits<float>::infinity();
    for_neighbours(w, h, p % w, p / w, [&](int q) {
      if (d[q] < k) v = std::max(v, img[q]);
    });
    img[p] = v;
    valid[static_cast<std::size_t>(p)] = 1;
  }
  return static_cast<std::size_t>(invalid);
}

void Morphology::reconstruct(int w, int h, std::vector<float>& marker,
                             const std::vector<float>& mask) {
  // Work on copies with a one-pixel border of -inf in both images: the border can neither raise
  // nor be raised, so the neighbours of every pixel are at fixed offsets, without bounds checks.
  constexpr float kLow = -std::numeric_limits<float>::infinity();
  const int pw = w + 2;
  const auto padded = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2);
  pad_marker_.assign(padded, kLow);
  pad_mask_.assign(padded, kLow);
  for (int y = 0; y < h; ++y) {
    const auto src = static_cast<std::ptrdiff_t>(y) * w;
    const auto dst = static_cast<std::ptrdiff_t>(y + 1) * pw + 1;
    std::copy(marker.begin() + src, marker.begin() + src + w, pad_marker_.begin() + dst);
    std::copy(mask.begin() + src, mask.begin() + src + w, pad_mask_.begin() + dst);
  }
  float* J = pad_marker_.data();
  const float* I = pad_mask_.data();
  const int offsets[8] = {-pw - 1, -pw, -pw + 1, -1, 1, pw - 1, pw, pw + 1};

  // FIFO queue of pixel indices: a ring buffer that doubles when full (rarely, if ever).
  std::size_t cap = 1;
  while (cap < padded + 1) cap <<= 1;
  if (ring_.size() < cap) ring_.resize(cap);
  std::size_t head = 0, count = 0;
  auto push = [&](int p) {
    if (count == ring_.size()) {
      std::vector<int> bigger(ring_.size() * 2);
      for (std::size_t i = 0; i < count; ++i) bigger[i] = ring_[(head + i) & (ring_.size() - 1)];
      ring_.swap(bigger);
      head = 0;
    }
    ring_[(head + count) & (ring_.size() - 1)] = p;
    ++count;
  };

  // Raster scan: dilation by the causal half of the 3 x 3 square, under the mask.
  for (int y = 1; y <= h; ++y) {
    for (int p = y * pw + 1, end = p + w; p < end; ++p) {
      const float v = std::max(std::max(J[p], J[p - 1]),
                               std::max(std::max(J[p - pw - 1], J[p - pw]), J[p - pw + 1]));
      J[p] = std::min(v, I[p]);
    }
  }
  // Anti-raster scan, queueing the pixels that could still raise an anti-causal neighbour.
  for (int y = h; y >= 1; --y) {
    for (int p = y * pw + w; p >= y * pw + 1; --p) {
      float v = std::max(std::max(J[p], J[p + 1]),
                         std::max(std::max(J[p + pw - 1], J[p + pw]), J[p + pw + 1]));
      v = std::min(v, I[p]);
      J[p] = v;
      auto raises = [&](int q) { return J[q] < v && J[q] < I[q]; };
      if (raises(p + 1) || raises(p + pw - 1) || raises(p + pw) || raises(p + pw + 1)) push(p);
    }
  }
  // Propagation.
  while (count > 0) {
    const int p = ring_[head];
    head = (head + 1) & (ring_.size() - 1);
    --count;
    const float v = J[p];
    for (const int o : offsets) {
      const int q = p + o;
      if (J[q] < v && I[q] != J[q]) {
        J[q] = std::min(v, I[q]);
        push(q);
      }
    }
  }
  for (int y = 0; y < h; ++y) {
    const auto src = pad_marker_.begin() + static_cast<std::ptrdiff_t>(y + 1) * pw + 1;
    std::copy(src, src + w, marker.begin() + static_cast<std::ptrdiff_t>(y) * w);
  }
}

namespace reference {

std::size_t fill_invalid(int w, int h, std::vector<float>& image,
                         std::vector<std::uint8_t>& valid) {
  const int n = w * h;
  const auto any_valid = std::any_of(valid.begin(), valid.begin() + n, [](auto v) { return v; });
  if (!any_valid) {
    for (int p = 0; p < n; ++p) image[static_cast<std::size_t>(p)] = 0.0f;
    return 0;
  }
  std::size_t filled = 0;
  std::vector<std::pair<int, float>> layer;
  for (;;) {
    // One conditional dilation: each invalid pixel next to a known one takes their maximum; the
    // condition (the invalid mask) shrinks after the pass, so each pixel changes once.
    layer.clear();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int p = y * w + x;
        if (valid[static_cast<std::size_t>(p)]) continue;
        float v = -std::numeric_limits<float>::infinity();
        bool any = false;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const int q = qy * w + qx;
            if (!valid[static_cast<std::size_t>(q)]) continue;
            v = std::max(v, image[static_cast<std::size_t>(q)]);
            any = true;
          }
        }
        if (any) layer.emplace_back(p, v);
      }
    }
    if (layer.empty()) break;
    for (const auto& [p, v] : layer) {
      image[static_cast<std::size_t>(p)] = v;
      valid[static_cast<std::size_t>(p)] = 1;
    }
    filled += layer.size();
  }
  return filled;
}

void reconstruct(int w, int h, std::vector<float>& marker, const std::vector<float>& mask) {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  for (std::size_t p = 0; p < n; ++p) marker[p] = std::min(marker[p], mask[p]);
  std::vector<float> next(marker.size());
  bool changed = true;
  while (changed) {
    // One geodesic dilation: 3 x 3 dilation of the whole image, then the minimum with the mask.
    changed = false;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t p =
            static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
        float v = marker[p];
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            v = std::max(v, marker[static_cast<std::size_t>(qy * w + qx)]);
          }
        }
        v = std::min(v, mask[p]);
        next[p] = v;
        changed = changed || v != marker[p];
      }
    }
    std::copy(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(n), marker.begin());
  }
}

}  // namespace reference
}  // namespace topview

// ---------------------------------------------------------------------------------------------
// The detector.

TopviewHeadDetector::TopviewHeadDetector(const TopviewConfig& config,
                                         const GroundPlane& floor_in_camera)
    : config_(config), floor_(floor_in_camera) {
  auto problems = config_.problems();
  const double norm = floor_.normal.norm();
  if (!std::isfinite(norm) || norm == 0) {
    problems.push_back("floor normal must be finite and non-zero");
  } else {
    floor_.normal /= norm;
    floor_.d /= norm;
    if (!std::isfinite(floor_.d) || floor_.d <= 0) {
      problems.push_back("floor d must be > 0 m (the camera above the floor, normal up)");
    }
  }
  if (problems.empty()) return;
  std::string text = "top-view head detector configuration:";
  for (const auto& p : problems) text += " " + p + ";";
  throw std::invalid_argument(text);
}

void TopviewHeadDetector::set_exclusions(const Eigen::Isometry3d& frame_T_camera,
                                         const std::vector<Eigen::AlignedBox3d>& boxes) {
  exclusion_T_camera_ = frame_T_camera.cast<float>();
  exclusions_.clear();
  for (const auto& b : boxes)
    exclusions_.emplace_back(b.min().cast<float>(), b.max().cast<float>());
}

std::vector<PersonDetection> TopviewHeadDetector::detect(const DepthFrame& frame) {
  std::vector<PersonDetection> out;
  run(frame, out, false);
  return out;
}

void TopviewHeadDetector::detect(const DepthFrame& frame, std::vector<PersonDetection>& out) {
  run(frame, out, false);
}

void TopviewHeadDetector::detect_reference(const DepthFrame& frame,
                                           std::vector<PersonDetection>& out) {
  run(frame, out, true);
}

void TopviewHeadDetector::run(const DepthFrame& frame, std::vector<PersonDetection>& out,
                              bool reference) {
  ++stats_.frames;
  out.clear();
  const int W = frame.width, H = frame.height;
  const bool intrinsics_ok = std::isfinite(frame.fx) && std::isfinite(frame.fy) &&
                             std::isfinite(frame.cx) && std::isfinite(frame.cy) && frame.fx > 0 &&
                             frame.fy > 0;
  if (W <= 0 || H <= 0 || !intrinsics_ok ||
      frame.metres.size() != static_cast<std::size_t>(W) * static_cast<std::size_t>(H)) {
    ++stats_.invalid_frames;
    return;
  }

  // 1. Rescaling: the first valid pixel of each block.
  const int w = std::min(config_.work_width, W), h = std::min(config_.work_height, H);
  ww_ = w;
  wh_ = h;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  depth_.resize(n);
  height_.resize(n);
  thresh_.resize(n);
  recon_.resize(n);
  valid_.resize(n);
  label_.resize(n);
  list_.resize(n);
  col0_.resize(static_cast<std::size_t>(w) + 1);
  row0_.resize(static_cast<std::size_t>(h) + 1);
  ray_x_.resize(static_cast<std::size_t>(w));
  ray_y_.resize(static_cast<std::size_t>(h));
  for (int x = 0; x <= w; ++x) {
    col0_[static_cast<std::size_t>(x)] =
        static_cast<int>(static_cast<long long>(x) * W / static_cast<long long>(w));
  }
  for (int y = 0; y <= h; ++y) {
    row0_[static_cast<std::size_t>(y)] =
        static_cast<int>(static_cast<long long>(y) * H / static_cast<long long>(h));
  }
  const double sx = static_cast<double>(w) / W, sy = static_cast<double>(h) / H;
  const double fx = frame.fx * sx, fy = frame.fy * sy, cx = frame.cx * sx, cy = frame.cy * sy;
  for (int x = 0; x < w; ++x) ray_x_[static_cast<std::size_t>(x)] = (x - cx) / fx;
  for (int y = 0; y < h; ++y) ray_y_[static_cast<std::size_t>(y)] = (y - cy) / fy;

  const float* src = frame.metres.data();
  for (int y = 0; y < h; ++y) {
    const int r0 = row0_[static_cast<std::size_t>(y)], r1 = row0_[static_cast<std::size_t>(y) + 1];
    for (int x = 0; x < w; ++x) {
      const int c0 = col0_[static_cast<std::size_t>(x)];
      const int c1 = col0_[static_cast<std::size_t>(x) + 1];
      float z = kNaN;
      for (int r = r0; r < r1 && !measured(z); ++r) {
        const float* row = src + static_cast<std::size_t>(r) * static_cast<std::size_t>(W);
        for (int c = c0; c < c1; ++c) {
          if (measured(row[c])) {
            z = row[c];
            break;
          }
        }
      }
      depth_[static_cast<std::size_t>(y * w + x)] = measured(z) ? z : kNaN;
    }
  }

  // 3. Heights above the floor (the seed's negation, generalised to a tilted camera).
  const Eigen::Vector3d& nrm = floor_.normal;
  for (int y = 0; y < h; ++y) {
    const double base = nrm.y() * ray_y_[static_cast<std::size_t>(y)] + nrm.z();
    for (int x = 0; x < w; ++x) {
      const auto p = static_cast<std::size_t>(y * w + x);
      const float z = depth_[p];
      const bool ok = measured(z);
      valid_[p] = ok ? 1 : 0;
      height_[p] = ok ? static_cast<float>(
                            z * (nrm.x() * ray_x_[static_cast<std::size_t>(x)] + base) + floor_.d)
                      : 0.0f;
    }
  }

  // 3b. Excluded structure is floor.
  stats_.excluded_pixels = 0;
  if (!exclusions_.empty()) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const auto p = static_cast<std::size_t>(y * w + x);
        if (!valid_[p]) continue;
        const float z = depth_[p];
        const Eigen::Vector3f q =
            exclusion_T_camera_ *
            Eigen::Vector3f(static_cast<float>(ray_x_[static_cast<std::size_t>(x)]) * z,
                            static_cast<float>(ray_y_[static_cast<std::size_t>(y)]) * z, z);
        for (const auto& b : exclusions_) {
          if (b.contains(q)) {
            height_[p] = 0.0F;
            ++stats_.excluded_pixels;
            break;
          }
        }
      }
    }
  }

  // 4. Interpolation of the invalid pixels.
  stats_.filled_pixels += reference ? topview::reference::fill_invalid(w, h, height_, valid_)
                                    : morph_.fill_invalid(w, h, height_, valid_);

  // 5a. Threshold.
  const auto lo = static_cast<float>(config_.min_height_m);
  const auto hi = static_cast<float>(config_.max_height_m);
  for (std::size_t p = 0; p < n; ++p) {
    const float f = height_[p];
    thresh_[p] = f >= lo && f <= hi ? f : 0.0f;
  }

  // 5b. Area opening of the foreground: 8-connected components smaller than the minimum area go
  // to 0. (A binary opening of what passed the threshold, the noise the seed means; a grey-level
  // area opening would also shave the tops of heads, which h-maxima flattens anyway.)
  const double min_area = config_.min_area_for(w, h);
  std::fill(label_.begin(), label_.end(), 0);
  int* list = list_.data();
  for (std::size_t s = 0; s < n; ++s) {
    if (thresh_[s] <= 0 || label_[s]) continue;
    int end = 0;
    list[end++] = static_cast<int>(s);
    label_[s] = 1;
    for (int i = 0; i < end; ++i) {
      const int p = list[i];
      for_neighbours(w, h, p % w, p / w, [&](int q) {
        const auto qs = static_cast<std::size_t>(q);
        if (thresh_[qs] > 0 && !label_[qs]) {
          label_[qs] = 1;
          list[end++] = q;
        }
      });
    }
    if (end < min_area) {
      for (int i = 0; i < end; ++i) thresh_[static_cast<std::size_t>(list[i])] = 0.0f;
    }
  }

  // 5c. h-maxima: reconstruction by dilation of max(f - h, 0) under f.
  const auto hh = static_cast<float>(config_.h_m);
  for (std::size_t p = 0; p < n; ++p) {
    recon_[p] = thresh_[p] > 0 ? std::max(thresh_[p] - hh, 0.0f) : 0.0f;
  }
  if (reference) {
    topview::reference::reconstruct(w, h, recon_, thresh_);
  } else {
    morph_.reconstruct(w, h, recon_, thresh_);
  }

  // 5d. Regional maxima of the h-maxima image (above 0): flat zones with no higher neighbour.
  // First mark the pixels that have a higher neighbour (most of them, on the slopes), then walk
  // the flat zones only from unmarked pixels: a zone that is all marked is no maximum.
  const float* R = recon_.data();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto p = static_cast<std::size_t>(y * w + x);
      if (R[p] <= 0) {
        label_[p] = 0;
        continue;
      }
      bool higher = false;
      for_neighbours(w, h, x, y, [&](int q) { higher = higher || R[q] > R[p]; });
      label_[p] = higher ? 2 : 0;  // 2: has a higher neighbour; 1: visited
    }
  }
  for (std::size_t s = 0; s < n; ++s) {
    if (R[s] <= 0 || label_[s]) continue;
    const float level = R[s];
    int end = 0;
    list[end++] = static_cast<int>(s);
    label_[s] = 1;
    bool is_max = true;
    for (int i = 0; i < end; ++i) {
      const int p = list[i];
      for_neighbours(w, h, p % w, p / w, [&](int q) {
        const auto qs = static_cast<std::size_t>(q);
        if (R[qs] > level) {
          is_max = false;
        } else if (R[qs] == level && label_[qs] != 1) {
          label_[qs] = 1;
          list[end++] = q;
        }
      });
    }
    if (!is_max) continue;
    ++stats_.regions;

    // 5e. Filters and the detection.
    if (end < min_area) {
      ++stats_.rejected_area;
      continue;
    }
    double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
    for (int i = 0; i < end; ++i) {
      const auto u = static_cast<double>(list[i] % w), v = static_cast<double>(list[i] / w);
      su += u;
      sv += v;
      suu += u * u;
      svv += v * v;
      suv += u * v;
    }
    const double area = end;
    const double mu = su / area, mv = sv / area;
    const auto [l1, l2] = eigen2(suu / area - mu * mu, suv / area - mu * mv, svv / area - mv * mv);
    const double aspect = l1 > 0 ? std::sqrt(std::max(l2, 0.0) / l1) : 1.0;
    if (aspect < config_.min_aspect) {
      ++stats_.rejected_aspect;
      continue;
    }

    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    Eigen::Vector3d top = Eigen::Vector3d::Zero();
    float top_height = -std::numeric_limits<float>::infinity();
    int points = 0;
    for (int i = 0; i < end; ++i) {
      const auto p = static_cast<std::size_t>(list[i]);
      const auto x = static_cast<std::size_t>(list[i] % w);
      const auto y = static_cast<std::size_t>(list[i] / w);
      const Eigen::Vector3d ray(ray_x_[x], ray_y_[y], 1.0);
      double z = depth_[p];
      if (!measured(depth_[p])) {
        // Interpolated: where the pixel's ray meets its height above the floor.
        const double along = nrm.dot(ray);
        z = std::abs(along) > 1e-9 ? (height_[p] - floor_.d) / along : -1.0;
        if (!(z > 0)) continue;
      }
      const Eigen::Vector3d q = z * ray;
      sum += q;
      outer.noalias() += q * q.transpose();
      ++points;
      if (height_[p] > top_height) {
        top_height = height_[p];
        top = q;
      }
    }
    if (points == 0) {
      ++stats_.rejected_area;
      continue;
    }
    const Eigen::Vector3d centroid = sum / points;
    const Eigen::Matrix3d cov = outer / points - centroid * centroid.transpose();
    // Spread across the floor: the covariance in a basis of the floor plane.
    const Eigen::Vector3d e1 = nrm.unitOrthogonal();
    const Eigen::Vector3d e2 = nrm.cross(e1);
    const double c11 = e1.dot(cov * e1), c12 = e1.dot(cov * e2), c22 = e2.dot(cov * e2);
    const double width_m = 4.0 * std::sqrt(std::max(eigen2(c11, c12, c22).first, 0.0));
    if (config_.max_width_m > 0 && width_m > config_.max_width_m) {
      ++stats_.rejected_width;
      continue;
    }
    PersonDetection d;
    d.centroid = centroid;
    d.bottom = floor_.project(centroid);
    d.top = top;
    d.height_m = floor_.signed_height(top);
    d.width_m = width_m;
    d.confidence = std::min(1.0, area / (2.0 * min_area)) * aspect;
    d.distance_m = centroid.norm();
    out.push_back(d);
    ++stats_.detections;
  }
}

}  // namespace ptg::detection
