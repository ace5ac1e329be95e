#include "components/detector/core/user_segmentation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "components/util/core/organised_outlier_removal.hpp"
#include "components/util/core/voxel_grid.hpp"

namespace ptg::detection {

namespace {

constexpr double kVgaPixels = 640.0 * 480.0;
constexpr std::uint16_t kCountMax = std::numeric_limits<std::uint16_t>::max();

void require(std::vector<std::string>& problems, bool ok, const std::string& text) {
  if (!ok) problems.push_back(text);
}

bool finite_nonneg(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

std::vector<std::string> UserConfig::problems() const {
  std::vector<std::string> p;
  require(p, learning_frames >= 1, "learning_frames must be >= 1");
  require(p, stable_frames >= 1 && stable_frames < kCountMax,
          "stable_frames must be in [1, 65534]");
  require(p, learning_frames >= stable_frames,
          "learning_frames must be >= stable_frames (the static scene must be learnt first)");
  require(p, absorb_frames >= 0 && absorb_frames < kCountMax,
          "absorb_frames must be in [0, 65534] (0 = never)");
  require(p, std::isfinite(background_rate) && background_rate > 0.0 && background_rate <= 1.0,
          "background_rate must be in (0, 1]");
  require(p, std::isfinite(noise_base_m) && noise_base_m > 0.0, "noise_base_m must be > 0 m");
  require(p, finite_nonneg(noise_k_per_m), "noise_k_per_m must be >= 0 1/m");
  require(p, finite_nonneg(min_depth_m), "min_depth_m must be >= 0 m");
  require(p, std::isfinite(max_depth_m) && max_depth_m > min_depth_m,
          "max_depth_m must be finite and > min_depth_m");
  require(p, std::isfinite(min_point_height_m), "min_point_height_m must be finite (m)");
  require(p, std::isfinite(join_base_m) && join_base_m > 0.0, "join_base_m must be > 0 m");
  require(p, finite_nonneg(join_k_per_m), "join_k_per_m must be >= 0 1/m");
  require(p, min_pixels_vga >= 1, "min_pixels_vga must be >= 1");
  require(p, erosion_size >= 0 && erosion_size <= 15, "erosion_size must be in [0, 15] pixels");
  require(p, std::isfinite(min_user_height_m), "min_user_height_m must be finite (m)");
  require(p, max_users >= 1, "max_users must be >= 1");
  require(p, finite_nonneg(voxel_m), "voxel_m must be >= 0 m (0 = no downsampling)");
  require(p, sor_k >= 0, "sor_k must be >= 0 (0 = no outlier removal)");
  require(p, sor_window >= 1 && sor_window <= 32, "sor_window must be in [1, 32] samples");
  require(p, std::isfinite(sor_alpha), "sor_alpha must be finite");
  return p;
}

UserSegmenter::UserSegmenter(const UserConfig& config, const GroundPlane& floor_in_camera)
    : config_(config), floor_(floor_in_camera) {
  auto problems = config_.problems();
  if (!floor_.normal.allFinite() || std::abs(floor_.normal.norm() - 1.0) > 1e-3 ||
      !std::isfinite(floor_.d)) {
    problems.push_back("the floor's normal must be a finite unit vector and d finite");
  }
  if (problems.empty()) return;
  std::string text = "user segmentation configuration:";
  for (const auto& p : problems) text += " " + p + ";";
  throw std::invalid_argument(text);
}

float UserSegmenter::background(int u, int v) const {
  if (u < 0 || v < 0 || u >= width_ || v >= height_) return 0.0F;
  return background_[static_cast<std::size_t>(v) * width_ + u];
}

bool UserSegmenter::valid(const DepthFrame& f) const {
  if (f.width <= 0 || f.height <= 0) return false;
  // 2^31 pixels would overflow the 32-bit pixel indices; no depth camera comes near.
  if (static_cast<std::uint64_t>(f.width) * static_cast<std::uint64_t>(f.height) >= (1ULL << 31)) {
    return false;
  }
  if (f.metres.size() != static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height)) {
    return false;
  }
  return std::isfinite(f.fx) && std::isfinite(f.fy) && f.fx > 0.0 && f.fy > 0.0 &&
         std::isfinite(f.cx) && std::isfinite(f.cy);
}

void UserSegmenter::reset_model(int width, int height) {
  if (width_ != 0) ++stats_.model_resets;
  width_ = width;
  height_ = height;
  frames_seen_ = 0;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  background_.assign(n, 0.0F);
  candidate_.assign(n, 0.0F);
  candidate_count_.assign(n, 0);
  foreground_.assign(n, 0);
  height_above_floor_.assign(n, 0.0F);
  labels_.assign(n, -1);
}

UserFrameResult UserSegmenter::segment(const DepthFrame& frame) {
  UserFrameResult out;
  segment(frame, out);
  return out;
}

void UserSegmenter::segment(const DepthFrame& frame, UserFrameResult& out) {
  ++stats_.frames;
  out.detections.clear();
  out.pixels.clear();
  out.background_ready = false;
  std::size_t users = 0;
  const auto finish = [&] { out.clouds.resize(users); };
  if (!valid(frame)) {
    ++stats_.bad_frames;
    finish();
    return;
  }
  if (frame.width != width_ || frame.height != height_) reset_model(frame.width, frame.height);

  ray_x_.resize(static_cast<std::size_t>(width_));
  ray_y_.resize(static_cast<std::size_t>(height_));
  for (int u = 0; u < width_; ++u) ray_x_[u] = static_cast<float>((u - frame.cx) / frame.fx);
  for (int v = 0; v < height_; ++v) ray_y_[v] = static_cast<float>((v - frame.cy) / frame.fy);

  const bool ready = frames_seen_ >= static_cast<std::uint64_t>(config_.learning_frames);
  update_background_and_foreground(frame, ready);
  ++frames_seen_;
  if (!ready) {
    ++stats_.learning_frames;
    finish();
    return;
  }
  out.background_ready = true;
  label_components(frame);

  const auto min_pixels = static_cast<std::size_t>(std::max(
      1.0,
      std::round(config_.min_pixels_vga * static_cast<double>(width_) * height_ / kVgaPixels)));
  order_.clear();
  for (std::uint32_t c = 0; c < components_.size(); ++c) {
    const Component& comp = components_[c];
    if (comp.end - comp.begin < min_pixels) {
      ++stats_.components_small;
    } else if (comp.max_height < config_.min_user_height_m) {
      ++stats_.components_short;
    } else {
      order_.push_back(c);
    }
  }
  // Largest first, so that max_users keeps the biggest (ties: image order, deterministic).
  std::stable_sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return components_[a].end - components_[a].begin > components_[b].end - components_[b].begin;
  });
  for (std::size_t k = 0; k < order_.size(); ++k) {
    if (users == static_cast<std::size_t>(config_.max_users)) {
      stats_.components_over_limit += order_.size() - k;
      break;
    }
    const std::uint32_t c = order_[k];
    if (out.clouds.size() <= users) out.clouds.emplace_back();
    PersonDetection det;
    if (!make_user(frame, components_[c], static_cast<std::int32_t>(c), det, out.clouds[users])) {
      continue;
    }
    out.detections.push_back(det);
    out.pixels.push_back(components_[c].end - components_[c].begin);
    ++users;
  }
  stats_.users += users;
  finish();
}

void UserSegmenter::update_background_and_foreground(const DepthFrame& frame, bool ready) {
  const float base = static_cast<float>(config_.noise_base_m);
  const float k = static_cast<float>(config_.noise_k_per_m);
  const float rate = static_cast<float>(config_.background_rate);
  const float min_z = static_cast<float>(config_.min_depth_m);
  const float max_z = static_cast<float>(config_.max_depth_m);
  const float min_h = static_cast<float>(config_.min_point_height_m);
  const auto stable = static_cast<std::uint16_t>(config_.stable_frames);
  const auto absorb = static_cast<std::uint16_t>(config_.absorb_frames);
  const Eigen::Vector3f n = floor_.normal.cast<float>();
  const auto d0 = static_cast<float>(floor_.d);
  const float* depth = frame.metres.data();
  std::uint64_t invalid = 0;
  std::uint64_t fg_count = 0;

  for (int v = 0; v < height_; ++v) {
    const float ry = ray_y_[v];
    for (int u = 0; u < width_; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width_ + u;
      const float z = depth[i];
      foreground_[i] = 0;
      if (!(z >= min_z && z <= max_z)) {  // NaN fails both
        ++invalid;
        continue;
      }
      float& bg = background_[i];
      const float tol = base + k * z * z;

      // Foreground against the model as it was before this frame. A pixel with no known
      // background (never steadily seen) counts as in front of an infinitely far one.
      if (ready && (bg == 0.0F || z < bg - tol)) {
        const float h = n.x() * (ray_x_[u] * z) + n.y() * (ry * z) + n.z() * z + d0;
        if (h >= min_h) {
          foreground_[i] = 1;
          height_above_floor_[i] = h;
          ++fg_count;
        }
      }

      // Background update.
      std::uint16_t& count = candidate_count_[i];
      if (bg > 0.0F && std::abs(z - bg) <= tol) {
        bg += rate * (z - bg);
        count = 0;
        continue;
      }
      float& cand = candidate_[i];
      if (count > 0 && std::abs(z - cand) <= tol) {
        if (count < kCountMax) ++count;
        cand += (z - cand) / static_cast<float>(count);
      } else {
        cand = z;
        count = 1;
      }
      if (bg == 0.0F || cand > bg) {
        if (count >= stable) {
          bg = cand;
          count = 0;
        }
      } else if (absorb > 0 && count >= absorb) {
        bg = cand;
        count = 0;
      }
    }
  }
  stats_.invalid_pixels += invalid;
  stats_.foreground_pixels += fg_count;
}

void UserSegmenter::label_components(const DepthFrame& frame) {
  const float base = static_cast<float>(config_.join_base_m);
  const float k = static_cast<float>(config_.join_k_per_m);
  const float* depth = frame.metres.data();
  std::fill(labels_.begin(), labels_.end(), -1);
  pixels_.clear();
  components_.clear();
  const int w = width_;
  const int h = height_;
  for (std::size_t seed = 0; seed < foreground_.size(); ++seed) {
    if (foreground_[seed] == 0 || labels_[seed] >= 0) continue;
    const auto label = static_cast<std::int32_t>(components_.size());
    Component comp;
    comp.begin = static_cast<std::uint32_t>(pixels_.size());
    comp.max_height = height_above_floor_[seed];
    comp.v_min = comp.v_max = static_cast<int>(seed / static_cast<std::size_t>(w));
    comp.u_min = comp.u_max = static_cast<int>(seed) - comp.v_min * w;
    labels_[seed] = label;
    stack_.clear();
    stack_.push_back(static_cast<std::uint32_t>(seed));
    while (!stack_.empty()) {
      const std::uint32_t i = stack_.back();
      stack_.pop_back();
      pixels_.push_back(i);
      comp.max_height = std::max(comp.max_height, height_above_floor_[i]);
      const int v = static_cast<int>(i / static_cast<std::uint32_t>(w));
      const int u = static_cast<int>(i) - v * w;
      comp.u_min = std::min(comp.u_min, u);
      comp.u_max = std::max(comp.u_max, u);
      comp.v_min = std::min(comp.v_min, v);
      comp.v_max = std::max(comp.v_max, v);
      const float z = depth[i];
      const float join = base + k * z * z;
      for (int dv = -1; dv <= 1; ++dv) {
        const int vv = v + dv;
        if (vv < 0 || vv >= h) continue;
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du;
          if (uu < 0 || uu >= w || (du == 0 && dv == 0)) continue;
          const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
          if (foreground_[j] == 0 || labels_[j] >= 0) continue;
          if (std::abs(depth[j] - z) >= join) continue;
          labels_[j] = label;
          stack_.push_back(static_cast<std::uint32_t>(j));
        }
      }
    }
    comp.end = static_cast<std::uint32_t>(pixels_.size());
    components_.push_back(comp);
  }
}

int UserSegmenter::sample_stride(const DepthFrame& frame, const Component& comp) {
  if (config_.voxel_m <= 0.0) return 1;
  // The median depth of about 200 of the user's pixels: one sample per voxel_m at that depth.
  const std::uint32_t count = comp.end - comp.begin;
  const std::uint32_t step = std::max<std::uint32_t>(1, count / 200);
  scratch_depths_.clear();
  for (std::uint32_t p = comp.begin; p < comp.end; p += step) {
    scratch_depths_.push_back(frame.metres[pixels_[p]]);
  }
  const auto mid =
      scratch_depths_.begin() + static_cast<std::ptrdiff_t>(scratch_depths_.size() / 2);
  std::nth_element(scratch_depths_.begin(), mid, scratch_depths_.end());
  const double pixels = config_.voxel_m * frame.fx / std::max(0.1F, *mid);
  return static_cast<int>(std::clamp(std::round(pixels), 1.0, 64.0));
}

void UserSegmenter::eroded_points(const DepthFrame& frame, const Component& comp,
                                  std::int32_t label, int stride) {
  // Erosion of this user's mask (seed 001 section 2.6.2): kernel offsets [lo, hi] per axis, the
  // anchor at size / 2 as OpenCV places it; pixels outside the image do not erode.
  const int size = config_.erosion_size;
  const int lo = size >= 2 ? -(size / 2) : 0;
  const int hi = size >= 2 ? size - 1 - size / 2 : 0;
  const int w = width_;
  const int h = height_;
  const float* depth = frame.metres.data();
  scratch_cloud_.clear();
  scratch_cells_.clear();
  // The pixels on the stride's lattice within the user's bounding box that are the user's, in
  // image order.
  const auto first = [stride](int from) { return (from + stride - 1) / stride * stride; };
  for (int v = first(comp.v_min); v <= comp.v_max; v += stride) {
    for (int u = first(comp.u_min); u <= comp.u_max; u += stride) {
      const std::uint32_t i = static_cast<std::uint32_t>(v) * static_cast<std::uint32_t>(w) +
                              static_cast<std::uint32_t>(u);
      if (labels_[i] != label) continue;
      bool keep = true;
      for (int dv = lo; dv <= hi && keep; ++dv) {
        const int vv = v + dv;
        if (vv < 0 || vv >= h) continue;
        for (int du = lo; du <= hi; ++du) {
          const int uu = u + du;
          if (uu < 0 || uu >= w) continue;
          if (labels_[static_cast<std::size_t>(vv) * w + uu] != label) {
            keep = false;
            break;
          }
        }
      }
      if (!keep) continue;
      const float z = depth[i];
      scratch_cloud_.emplace_back(ray_x_[u] * z, ray_y_[v] * z, z);
      scratch_cells_.push_back({u / stride, v / stride});
    }
  }
}

bool UserSegmenter::make_user(const DepthFrame& frame, const Component& comp, std::int32_t label,
                              PersonDetection& det, std::vector<Eigen::Vector3f>& cloud) {
  std::size_t before_sor = 0;
  if (config_.sor_search == UserConfig::OutlierSearch::kImageWindow) {
    eroded_points(frame, comp, label, sample_stride(frame, comp));
    before_sor = scratch_cloud_.size();
    if (config_.sor_k > 0) {
      stats_.outliers_removed +=
          geometry::organised_outlier_removal(scratch_cloud_, scratch_cells_,
                                              {.k = static_cast<std::size_t>(config_.sor_k),
                                               .alpha = config_.sor_alpha,
                                               .radius = config_.sor_window,
                                               .max_radius = 2 * config_.sor_window},
                                              organised_sor_);
    }
    cloud.swap(scratch_cloud_);
  } else {
    eroded_points(frame, comp, label, 1);
    if (config_.voxel_m > 0.0) {
      cloud = geometry::voxel_grid(scratch_cloud_, static_cast<float>(config_.voxel_m)).points;
    } else {
      cloud.swap(scratch_cloud_);
    }
    before_sor = cloud.size();
    if (config_.sor_k > 0) {
      stats_.outliers_removed += geometry::statistical_outlier_removal(
          cloud, static_cast<std::size_t>(config_.sor_k), config_.sor_alpha, sor_);
    }
  }
  if (cloud.size() < 3) {
    ++stats_.components_small;  // eroded or filtered away
    return false;
  }

  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double top_h = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d top = Eigen::Vector3d::Zero();
  for (const auto& pf : cloud) {
    const Eigen::Vector3d p = pf.cast<double>();
    sum += p;
    const double hp = floor_.signed_height(p);
    if (hp > top_h) {
      top_h = hp;
      top = p;
    }
  }
  if (top_h < config_.min_user_height_m) {
    ++stats_.components_short;  // was tall only through outliers
    return false;
  }
  const Eigen::Vector3d centroid = sum / static_cast<double>(cloud.size());
  // Width across the view: along the horizontal direction perpendicular to the line of sight.
  Eigen::Vector3d across = floor_.normal.cross(centroid);
  if (across.norm() < 1e-9) across = Eigen::Vector3d::UnitX();
  across.normalize();
  double lo_x = std::numeric_limits<double>::infinity();
  double hi_x = -lo_x;
  for (const auto& pf : cloud) {
    const double x = across.dot(pf.cast<double>());
    lo_x = std::min(lo_x, x);
    hi_x = std::max(hi_x, x);
  }

  det.centroid = centroid;
  det.bottom = floor_.project(centroid);  // seed 001 section 2.6.5: the centroid on the floor
  det.top = top;
  det.height_m = top_h;
  det.width_m = hi_x - lo_x;
  // Confidence: the share of the user's points that SOR kept (1 for a clean silhouette).
  det.confidence =
      before_sor > 0 ? static_cast<double>(cloud.size()) / static_cast<double>(before_sor) : 0.0;
  det.distance_m = centroid.norm();
  return true;
}

}  // namespace ptg::detection
