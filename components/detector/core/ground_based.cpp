#include "components/detector/core/ground_based.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace ptg::detection {

namespace {

constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
// 21 bits per voxel axis, offset to be unsigned: +-6 km at 6 cm.
constexpr std::int32_t kAxisOffset = 1 << 20;
constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << 21) - 1;

std::uint64_t pack(std::int32_t ix, std::int32_t iy, std::int32_t iz) {
  const auto axis = [](std::int32_t v) {
    return static_cast<std::uint64_t>(v + kAxisOffset) & kAxisMask;
  };
  return axis(ix) | (axis(iy) << 21) | (axis(iz) << 42);
}

// Fibonacci hashing: the packed keys of neighbouring voxels differ in few low bits.
std::size_t slot_of(std::uint64_t key, int shift) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift);
}

std::int32_t floor_index(double v) {
  return static_cast<std::int32_t>(std::floor(v));
}

}  // namespace

std::vector<std::string> GroundBasedConfig::problems() const {
  std::vector<std::string> out;
  const auto positive = [&](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) out.push_back(std::string(name) + ": expected > 0");
  };
  positive(voxel_m, "voxel_m");
  positive(min_height_m, "min_height_m");
  positive(max_height_m, "max_height_m");
  positive(min_width_m, "min_width_m");
  positive(max_width_m, "max_width_m");
  positive(heads_min_distance_m, "heads_min_distance_m");
  positive(merge_distance_m, "merge_distance_m");
  positive(max_range_m, "max_range_m");
  if (sampling_factor < 1 || sampling_factor > 16) {
    out.push_back("sampling_factor: expected 1..16, got " + std::to_string(sampling_factor));
  }
  if (min_height_m >= max_height_m) out.push_back("min_height_m: expected < max_height_m");
  if (min_width_m >= max_width_m) out.push_back("min_width_m: expected < max_width_m");
  if (!(ground_band_m >= 0)) out.push_back("ground_band_m: expected >= 0 (0: 2 x voxel_m)");
  if (!(min_range_m >= 0) || min_range_m >= max_range_m) {
    out.push_back("min_range_m: expected 0 <= min_range_m < max_range_m");
  }
  return out;
}

Intrinsics intrinsics_from_cloud(const CloudView& cloud) {
  // u = fx * (x / z) + cx: a line per axis, fitted over a sparse grid of valid pixels.
  struct Line {
    double n = 0, s = 0, t = 0, ss = 0, st = 0;
    void add(double a, double b) {
      n += 1;
      s += a;
      t += b;
      ss += a * a;
      st += a * b;
    }
    std::pair<double, double> fit() const {
      const double det = n * ss - s * s;
      if (std::abs(det) < 1e-12) return {0, 0};
      return {(n * st - s * t) / det, (ss * t - s * st) / det};
    }
  };
  Line horizontal, vertical;
  if (cloud.x == nullptr || cloud.y == nullptr || cloud.z == nullptr) return {};
  const int step = std::max(1, std::min(cloud.width, cloud.height) / 60);
  for (int v = 0; v < cloud.height; v += step) {
    for (int u = 0; u < cloud.width; u += step) {
      const auto i = static_cast<std::size_t>(v) * static_cast<std::size_t>(cloud.width) +
                     static_cast<std::size_t>(u);
      const double z = cloud.z[i];
      if (!(z > 0) || !std::isfinite(cloud.x[i]) || !std::isfinite(cloud.y[i])) continue;
      horizontal.add(cloud.x[i] / z, u);
      vertical.add(cloud.y[i] / z, v);
    }
  }
  if (horizontal.n < 100) return {};
  const auto [fx, cx] = horizontal.fit();
  const auto [fy, cy] = vertical.fit();
  if (!(fx > 0) || !(fy > 0)) return {};
  return {fx, fy, cx, cy};
}

struct GroundBasedDetector::Cluster {
  std::vector<std::uint32_t> voxels;
  double height = 0;                    // highest voxel above the ground
  Eigen::Vector3d bottom, top, centre;  // PCL's theoretical bottom, top and centre
  Eigen::Vector3d mean;                 // of the voxel centroids
  double min_x = 0, max_x = 0;          // along the ground's horizontal axis across the view
};

GroundBasedDetector::GroundBasedDetector(const GroundBasedConfig& config,
                                         const GroundPlane& ground_in_camera)
    : config_(config), ground_(ground_in_camera), frame_ground_(ground_in_camera) {
  if (const auto p = config_.problems(); !p.empty()) {
    std::string message = "ground-based detector:";
    for (const auto& line : p) message += " " + line + ";";
    throw std::invalid_argument(message);
  }
  if (!ground_.normal.allFinite() || std::abs(ground_.normal.norm() - 1.0) > 1e-3 ||
      !std::isfinite(ground_.d)) {
    throw std::invalid_argument(
        "ground-based detector: the ground plane's normal must be a unit "
        "vector and its offset finite");
  }
  ground_.normal.normalize();
  frame_ground_ = ground_;
  keys_.assign(std::size_t{1} << 15, kEmpty);
  slot_voxel_.assign(keys_.size(), 0);
}

void GroundBasedDetector::set_exclusions(const Eigen::Isometry3d& frame_T_camera,
                                         const std::vector<Eigen::AlignedBox3d>& boxes) {
  exclusion_T_camera_ = frame_T_camera.cast<float>();
  exclusions_.clear();
  for (const auto& b : boxes)
    exclusions_.emplace_back(b.min().cast<float>(), b.max().cast<float>());
}

std::uint32_t GroundBasedDetector::find(std::uint32_t v) {
  while (parent_[v] != v) {
    parent_[v] = parent_[parent_[v]];
    v = parent_[v];
  }
  return v;
}

void GroundBasedDetector::voxelise(const CloudView& cloud) {
  for (const auto slot : used_slots_) keys_[slot] = kEmpty;
  used_slots_.clear();
  voxels_.clear();
  ground_sum_.setZero();
  ground_outer_.setZero();
  ground_count_ = 0;

  const Eigen::Vector3f up = ground_.normal.cast<float>();
  const Eigen::Vector3f ax = axis_x_.cast<float>();
  const Eigen::Vector3f ay = axis_y_.cast<float>();
  const auto d = static_cast<float>(ground_.d);
  const auto inverse = static_cast<float>(1.0 / config_.voxel_m);
  const auto band =
      static_cast<float>(config_.ground_band_m > 0 ? config_.ground_band_m : 2 * config_.voxel_m);
  const auto min_z = static_cast<float>(config_.min_range_m);
  const auto max_z = static_cast<float>(config_.max_range_m);
  int shift = 64 - static_cast<int>(std::log2(keys_.size()));
  std::uint64_t last_key = kEmpty;
  std::uint32_t last_voxel = 0;
  std::uint64_t non_finite = 0, ground = 0, excluded = 0;

  const auto grow = [&] {
    // Keep the load under a half: double the table and reinsert every voxel.
    keys_.assign(keys_.size() * 2, kEmpty);
    slot_voxel_.assign(keys_.size(), 0);
    used_slots_.clear();
    shift = 64 - static_cast<int>(std::log2(keys_.size()));
    for (std::uint32_t i = 0; i < voxels_.size(); ++i) {
      const auto key = pack(voxels_[i].ix, voxels_[i].iy, voxels_[i].iz);
      auto slot = slot_of(key, shift);
      while (keys_[slot] != kEmpty) slot = (slot + 1) & (keys_.size() - 1);
      keys_[slot] = key;
      slot_voxel_[slot] = i;
      used_slots_.push_back(static_cast<std::uint32_t>(slot));
    }
    last_key = kEmpty;
  };

  const auto step = static_cast<std::size_t>(config_.sampling_factor);
  for (std::size_t v = 0; v < static_cast<std::size_t>(cloud.height); v += step) {
    const std::size_t row = v * static_cast<std::size_t>(cloud.width);
    for (std::size_t u = 0; u < static_cast<std::size_t>(cloud.width); u += step) {
      const std::size_t i = row + u;
      const float px = cloud.x[i], py = cloud.y[i], pz = cloud.z[i];
      if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) {
        ++non_finite;
        continue;
      }
      if (pz < min_z || pz > max_z) continue;
      const Eigen::Vector3f p(px, py, pz);
      if (!exclusions_.empty()) {
        const Eigen::Vector3f q = exclusion_T_camera_ * p;
        if (std::any_of(exclusions_.begin(), exclusions_.end(),
                        [&](const Eigen::AlignedBox3f& b) { return b.contains(q); })) {
          ++excluded;
          continue;
        }
      }
      const float h = up.dot(p) + d;
      if (h < band) {
        if (h > -band) {
          const Eigen::Vector3d q = p.cast<double>();
          ground_sum_ += q;
          ground_outer_ += q * q.transpose();
          ++ground_count_;
        }
        ++ground;
        continue;
      }
      const std::int32_t ix = floor_index(ax.dot(p) * inverse);
      const std::int32_t iy = floor_index(ay.dot(p) * inverse);
      const std::int32_t iz = floor_index(h * inverse);
      const std::uint64_t key = pack(ix, iy, iz);
      if (key != last_key) {
        auto slot = slot_of(key, shift);
        while (keys_[slot] != kEmpty && keys_[slot] != key) {
          slot = (slot + 1) & (keys_.size() - 1);
        }
        if (keys_[slot] == kEmpty) {
          keys_[slot] = key;
          slot_voxel_[slot] = static_cast<std::uint32_t>(voxels_.size());
          used_slots_.push_back(static_cast<std::uint32_t>(slot));
          Voxel fresh;
          fresh.ix = ix;
          fresh.iy = iy;
          fresh.iz = iz;
          voxels_.push_back(fresh);
          last_voxel = slot_voxel_[slot];
          if (2 * voxels_.size() > keys_.size()) grow();
        } else {
          last_voxel = slot_voxel_[slot];
        }
        last_key = key;
      }
      auto& voxel = voxels_[last_voxel];
      voxel.sum += p;
      ++voxel.count;
    }
  }
  stats_.non_finite_points += non_finite;
  stats_.ground_points = ground;
  stats_.excluded_points = excluded;
  stats_.voxels = voxels_.size();
}

void GroundBasedDetector::refit_ground() {
  frame_ground_ = ground_;
  if (!config_.refit_ground) return;
  const std::size_t needed =
      config_.refit_min_points > 0
          ? config_.refit_min_points
          : static_cast<std::size_t>(3000.0 / (config_.sampling_factor * config_.sampling_factor));
  if (ground_count_ < std::max<std::size_t>(needed, 3)) return;
  const Eigen::Vector3d mean = ground_sum_ / static_cast<double>(ground_count_);
  const Eigen::Matrix3d covariance =
      ground_outer_ / static_cast<double>(ground_count_) - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d normal = solver.eigenvectors().col(0);  // smallest eigenvalue
  if (normal.dot(ground_.normal) < 0) normal = -normal;
  const double d = -normal.dot(mean);
  // A refit is the same floor seen better; a plane tilted or shifted far from the configured one
  // is a table, a bed or a crowd's feet, and is refused.
  constexpr double kMaxTiltCos = 0.9848;  // 10 degrees
  constexpr double kMaxShiftM = 0.15;
  if (normal.dot(ground_.normal) < kMaxTiltCos || std::abs(d - ground_.d) > kMaxShiftM) {
    ++stats_.ground_refits_refused;
    return;
  }
  frame_ground_ = GroundPlane{normal, d};
  ++stats_.ground_refits;
}

void GroundBasedDetector::cluster_voxels() {
  const std::size_t n = voxels_.size();
  centroids_.resize(n);
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0U);
  for (std::size_t i = 0; i < n; ++i) centroids_[i] = voxels_[i].sum / voxels_[i].count;
  // PCL clusters voxel centroids within 2 x voxel (Euclidean cluster extraction); joining a voxel
  // with those of its 26 neighbours whose centroids are that close gives the same clusters on
  // surfaces, where a gap of a whole empty voxel between two occupied ones does not occur.
  const auto tolerance2 = static_cast<float>(4 * config_.voxel_m * config_.voxel_m);
  const int shift = 64 - static_cast<int>(std::log2(keys_.size()));
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto& v = voxels_[i];
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          // Each pair once: only neighbours after this voxel in (z, y, x) order.
          if (dz < 0 || (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0)))) continue;
          const auto key = pack(v.ix + dx, v.iy + dy, v.iz + dz);
          auto slot = slot_of(key, shift);
          while (keys_[slot] != kEmpty && keys_[slot] != key) {
            slot = (slot + 1) & (keys_.size() - 1);
          }
          if (keys_[slot] == kEmpty) continue;
          const auto j = slot_voxel_[slot];
          if ((centroids_[i] - centroids_[j]).squaredNorm() > tolerance2) continue;
          const auto a = find(i), b = find(j);
          if (a != b) parent_[std::max(a, b)] = std::min(a, b);
        }
      }
    }
  }
}

std::vector<GroundBasedDetector::Cluster> GroundBasedDetector::person_clusters() {
  const auto& g = frame_ground_;
  const double voxel2 = config_.voxel_m * config_.voxel_m;
  const auto min_voxels =
      static_cast<std::size_t>(config_.min_height_m * config_.min_width_m / voxel2);
  const auto max_voxels =
      static_cast<std::size_t>(config_.max_height_m * config_.max_width_m / voxel2);

  // The properties of a set of voxels as PCL's PersonCluster defines them (with head_centroid):
  // height = highest point above the ground; the head = the voxels in the top eighth of it; the
  // theoretical bottom = the head's centroid on the floor, top and centre straight above it.
  const auto describe = [&](std::vector<std::uint32_t> members) {
    Cluster c;
    c.voxels = std::move(members);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    c.min_x = std::numeric_limits<double>::max();
    c.max_x = std::numeric_limits<double>::lowest();
    for (const auto m : c.voxels) {
      const Eigen::Vector3d p = centroids_[m].cast<double>();
      sum += p;
      c.height = std::max(c.height, g.signed_height(p));
      const double x = axis_x_.dot(p);
      c.min_x = std::min(c.min_x, x);
      c.max_x = std::max(c.max_x, x);
    }
    c.mean = sum / static_cast<double>(c.voxels.size());
    Eigen::Vector3d anchor = c.mean;
    if (config_.head_centroid) {
      Eigen::Vector3d head = Eigen::Vector3d::Zero();
      int count = 0;
      for (const auto m : c.voxels) {
        const Eigen::Vector3d p = centroids_[m].cast<double>();
        if (g.signed_height(p) > c.height - c.height / 8) {
          head += p;
          ++count;
        }
      }
      if (count > 0) anchor = head / count;
    }
    c.bottom = g.project(anchor);
    c.top = c.bottom + g.normal * c.height;
    c.centre = c.bottom + g.normal * (c.height / 2);
    return c;
  };

  // Euclidean clusters within the size limits.
  std::vector<std::vector<std::uint32_t>> groups;
  {
    std::vector<std::int32_t> group_of(voxels_.size(), -1);
    for (std::uint32_t i = 0; i < voxels_.size(); ++i) {
      auto root = i;
      while (parent_[root] != root) root = parent_[root];
      if (group_of[root] < 0) {
        group_of[root] = static_cast<std::int32_t>(groups.size());
        groups.emplace_back();
      }
      groups[static_cast<std::size_t>(group_of[root])].push_back(i);
    }
  }
  std::vector<Cluster> clusters;
  for (auto& members : groups) {
    if (members.size() < min_voxels || members.size() > max_voxels) {
      ++stats_.rejected_size;
      continue;
    }
    auto c = describe(std::move(members));
    if (c.height <= config_.max_height_m) {
      clusters.push_back(std::move(c));
    } else {
      ++stats_.rejected_height;
    }
  }

  // Clusters whose centres are close on the floor are one person seen in pieces (an arm, a
  // head over a table): merged, as in PCL's head-based subclustering.
  std::vector<Cluster> merged;
  {
    std::vector<bool> used(clusters.size(), false);
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      if (used[i]) continue;
      used[i] = true;
      std::vector<std::uint32_t> members = clusters[i].voxels;
      bool grew = false;
      for (std::size_t j = i + 1; j < clusters.size(); ++j) {
        if (used[j]) continue;
        if ((clusters[i].bottom - clusters[j].bottom).norm() < config_.merge_distance_m) {
          used[j] = true;
          members.insert(members.end(), clusters[j].voxels.begin(), clusters[j].voxels.end());
          grew = true;
        }
      }
      merged.push_back(grew ? describe(std::move(members)) : std::move(clusters[i]));
    }
  }

  // Head-based subclustering: the height profile across the view (bins of one voxel along the
  // ground's x axis); more than one well-separated maximum means people side by side, and each
  // voxel goes to the first head within heads_min_distance on the floor.
  std::vector<Cluster> out;
  const double bin = config_.voxel_m;
  for (auto& c : merged) {
    if (!(c.height > config_.min_height_m && c.height < config_.max_height_m)) {
      ++stats_.rejected_height;
      continue;
    }
    if (c.voxels.size() <= static_cast<std::size_t>(1.5 * static_cast<double>(min_voxels))) {
      out.push_back(std::move(c));
      continue;
    }
    const auto bins = static_cast<std::size_t>((c.max_x - c.min_x) / bin) + 1;
    std::vector<double> profile(bins, 0.0);
    std::vector<std::uint32_t> highest(bins, 0);
    for (const auto m : c.voxels) {
      const Eigen::Vector3d p = centroids_[m].cast<double>();
      const auto b = std::min(bins - 1, static_cast<std::size_t>((axis_x_.dot(p) - c.min_x) / bin));
      const double h = g.signed_height(p);
      if (h > profile[b]) {
        profile[b] = h;
        highest[b] = m;
      }
    }
    // Local maxima of the profile; a plateau counts once, at its middle.
    std::vector<std::size_t> maxima;
    for (std::size_t b = 0; b < bins;) {
      std::size_t e = b;
      while (e + 1 < bins && profile[e + 1] == profile[b]) ++e;
      const bool left_lower = b == 0 || profile[b - 1] < profile[b];
      const bool right_lower = e + 1 == bins || profile[e + 1] < profile[b];
      if (left_lower && right_lower && profile[b] > 0) maxima.push_back((b + e) / 2);
      b = e + 1;
    }
    std::sort(maxima.begin(), maxima.end(),
              [&](std::size_t a, std::size_t b) { return profile[a] > profile[b]; });
    std::vector<Eigen::Vector3d> heads;  // floor projections of the kept maxima, highest first
    for (const auto b : maxima) {
      const Eigen::Vector3d foot = g.project(centroids_[highest[b]].cast<double>());
      const bool separate = std::all_of(heads.begin(), heads.end(), [&](const auto& h) {
        return (h - foot).norm() >= config_.heads_min_distance_m;
      });
      if (separate) heads.push_back(foot);
    }
    if (heads.size() <= 1) {
      out.push_back(std::move(c));
      continue;
    }
    std::vector<std::vector<std::uint32_t>> parts(heads.size());
    for (const auto m : c.voxels) {
      const Eigen::Vector3d foot = g.project(centroids_[m].cast<double>());
      for (std::size_t h = 0; h < heads.size(); ++h) {
        if ((foot - heads[h]).norm() < config_.heads_min_distance_m) {
          parts[h].push_back(m);
          break;
        }
      }
    }
    for (auto& part : parts) {
      if (part.size() <= min_voxels) continue;
      auto person = describe(std::move(part));
      // A part beside a head can be a shoulder or a child-height object: the limits hold for
      // each person, not only for the group (PCL's app does not check them again).
      if (person.height > config_.min_height_m) {
        out.push_back(std::move(person));
      } else {
        ++stats_.rejected_height;
      }
    }
  }
  return out;
}

const Intrinsics& GroundBasedDetector::intrinsics_for(const CloudView& cloud,
                                                      const Intrinsics& given) {
  if (given.valid()) return given;
  if (fitted_size_ != cloud.size() || !fitted_.valid()) {
    fitted_ = intrinsics_from_cloud(cloud);
    fitted_size_ = cloud.size();
  }
  return fitted_;
}

std::vector<PersonDetection> GroundBasedDetector::detect(const CloudView& cloud,
                                                         const Intrinsics& intrinsics,
                                                         const WindowClassifier& classifier) {
  ++stats_.frames;
  if (cloud.x == nullptr || cloud.y == nullptr || cloud.z == nullptr || cloud.width <= 0 ||
      cloud.height <= 0) {
    ++stats_.bad_frames;
    return {};
  }
  // The ground frame: up = the plane's normal; x = the camera's x laid on the floor (or its z,
  // for a camera looking straight down its own x).
  const Eigen::Vector3d& up = ground_.normal;
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - up * up.x();
  if (x.norm() < 0.1) x = Eigen::Vector3d::UnitZ() - up * up.z();
  axis_x_ = x.normalized();
  axis_y_ = up.cross(axis_x_);

  voxelise(cloud);
  refit_ground();
  cluster_voxels();
  const auto clusters = person_clusters();
  stats_.clusters = clusters.size();

  std::vector<PersonDetection> out;
  const auto& camera = intrinsics_for(cloud, intrinsics);
  const bool scored = static_cast<bool>(classifier) && camera.valid();
  const auto pixel = [&](const Eigen::Vector3d& q) {
    return Eigen::Vector2d(camera.fx * q.x() / q.z() + camera.cx,
                           camera.fy * q.y() / q.z() + camera.cy);
  };
  for (const auto& c : clusters) {
    if (camera.valid() && config_.top_margin_px > 0 && c.top.z() > 0 &&
        pixel(c.top).y() < config_.top_margin_px) {
      ++stats_.rejected_cut;
      continue;
    }
    PersonDetection p;
    p.centroid = c.centre;
    p.bottom = c.bottom;
    p.top = c.top;
    p.height_m = c.height;
    p.width_m = c.max_x - c.min_x + config_.voxel_m;
    p.distance_m = c.centre.norm();
    p.confidence = 1.0;
    if (scored) {
      const Eigen::Vector2d bottom = pixel(c.bottom), top = pixel(c.top), centre = pixel(c.centre);
      p.confidence = classifier(PersonWindow{bottom.y() - top.y(), centre.x(), centre.y()});
      if (!(p.confidence > config_.min_confidence)) {
        ++stats_.rejected_confidence;
        continue;
      }
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace ptg::detection
