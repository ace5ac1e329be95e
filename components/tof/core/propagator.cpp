#include "components/tof/core/propagator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "components/util/core/kd_tree.hpp"
#include "components/util/core/voxel_grid.hpp"

namespace ptg::tof {

namespace {

constexpr float kFlowScale = 64.0F;  // flow_q units per pixel
constexpr double kNsPerS = 1e9;

// The row of pixel i in an image `width` wide (an integer division, on purpose).
std::size_t row_of(std::size_t i, int width) {
  return i / static_cast<std::size_t>(width);
}

bool finite_positive(float v) {
  return std::isfinite(v) && v > 0.0F;
}

}  // namespace

std::vector<std::string> PropagatorConfig::problems() const {
  std::vector<std::string> out;
  if (!(max_delay_s > 0)) out.emplace_back("max_delay_s: expected > 0 s");
  if (max_frames < 2) out.emplace_back("max_frames: expected >= 2");
  if (!(distance_m > 0)) out.emplace_back("distance_m: expected > 0 m");
  if (!(ground_truth_voxel_m >= 0)) out.emplace_back("ground_truth_voxel_m: expected >= 0 m");
  if (!(match_tolerance_s > 0)) out.emplace_back("match_tolerance_s: expected > 0 s");
  if (!(max_frame_gap_s > 0)) out.emplace_back("max_frame_gap_s: expected > 0 s");
  if (!(probability_threshold > 0 && probability_threshold <= 1)) {
    out.emplace_back("probability_threshold: expected in (0, 1]");
  }
  if (!(flood_step_m >= 0)) out.emplace_back("flood_step_m: expected >= 0 m");
  if (!(target_radius_m > 0)) out.emplace_back("target_radius_m: expected > 0 m");
  if (!(max_ground_truth_hz >= 0)) out.emplace_back("max_ground_truth_hz: expected >= 0 Hz");
  if (!(entry_prediction_s >= 0)) out.emplace_back("entry_prediction_s: expected >= 0 s");
  if (!(entry_margin_m >= 0)) out.emplace_back("entry_margin_m: expected >= 0 m");
  for (auto& p : background.problems()) out.push_back("background." + p);
  return out;
}

Propagator::Propagator(const PropagatorConfig& config) : config_(config) {
  if (const auto p = config_.problems(); !p.empty()) {
    throw std::invalid_argument("tof propagator: " + p.front());
  }
  flow_method_.emplace(config_.flow);
  found_at_ = static_cast<std::uint8_t>(std::ceil(config_.probability_threshold * 255.0 - 1e-9));
}

std::size_t Propagator::buffer_bytes() const {
  std::size_t bytes = 0;
  for (const auto& f : frames_) {
    bytes += sizeof(Frame) + f.depth_mm.capacity() * sizeof(std::uint16_t) +
             f.flow_q.capacity() * sizeof(std::int16_t) + f.probability.capacity() +
             f.label.capacity();
  }
  return bytes;
}

std::int64_t Propagator::oldest_stamp_ns() const {
  return frames_.empty() ? 0 : frames_.front().stamp_ns;
}
std::int64_t Propagator::newest_stamp_ns() const {
  return frames_.empty() ? 0 : frames_.back().stamp_ns;
}

Propagator::Frame& Propagator::push_frame(std::int64_t stamp_ns) {
  const auto max_age = static_cast<std::int64_t>(config_.max_delay_s * kNsPerS);
  while (!frames_.empty() &&
         (frames_.size() >= config_.max_frames || stamp_ns - frames_.front().stamp_ns > max_age)) {
    spare_.push_back(std::move(frames_.front()));
    frames_.pop_front();
  }
  Frame f;
  if (!spare_.empty()) {
    f = std::move(spare_.back());
    spare_.pop_back();
  }
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  f.stamp_ns = stamp_ns;
  f.depth_mm.resize(n);
  f.flow_q.resize(2 * n);
  f.probability.assign(n, 0);
  f.label.assign(n, 0);
  f.has_flow = false;
  frames_.push_back(std::move(f));
  return frames_.back();
}

void Propagator::learn_rays(const ToFInput& frame) {
  const auto n = rays_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (ray_known_[i] != 0) continue;
    const float z = frame.z[i];
    if (!finite_positive(z) || !std::isfinite(frame.x[i]) || !std::isfinite(frame.y[i])) continue;
    rays_[i] = {frame.x[i] / z, frame.y[i] / z};
    ray_known_[i] = 1;
  }
}

Eigen::Vector3f Propagator::point_of(const Frame& f, std::size_t i) const {
  const float d = static_cast<float>(f.depth_mm[i]) * 0.001F;
  return {rays_[i].x() * d, rays_[i].y() * d, d};
}

std::span<const float> Propagator::metres_of(const Frame& f) {
  const auto n = f.depth_mm.size();
  depth_scratch_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    depth_scratch_[i] = f.depth_mm[i] == 0 ? std::numeric_limits<float>::quiet_NaN()
                                           : static_cast<float>(f.depth_mm[i]) * 0.001F;
  }
  return depth_scratch_;
}

std::optional<Segmentation> Propagator::on_frame(const ToFInput& frame) {
  const auto n = static_cast<std::size_t>(std::max(frame.width, 0)) *
                 static_cast<std::size_t>(std::max(frame.height, 0));
  if (n == 0 || frame.depth.size() != n || frame.amplitude.size() != n || frame.x.size() != n ||
      frame.y.size() != n || frame.z.size() != n) {
    ++stats_.frames_refused;
    return std::nullopt;
  }
  if (!frames_.empty() && frame.stamp_ns <= frames_.back().stamp_ns) {
    ++stats_.frames_out_of_order;
    return std::nullopt;
  }
  if (frame.width != width_ || frame.height != height_) {
    // A new camera mode: nothing buffered applies to it.
    width_ = frame.width;
    height_ = frame.height;
    frames_.clear();
    spare_.clear();
    rays_.assign(n, Eigen::Vector2f::Zero());
    ray_known_.assign(n, 0);
    previous_amplitude_.clear();
    background_.emplace(width_, height_, config_.background);
    // The pixel limits are for 160x120; a 64x48 camera sees a person in a sixth of the pixels.
    const double scale = static_cast<double>(n) / (160.0 * 120.0);
    min_region_pixels_ = std::max<std::size_t>(
        2, static_cast<std::size_t>(
               std::lround(static_cast<double>(config_.min_region_pixels) * scale)));
    min_target_pixels_ = std::max<std::size_t>(
        2, static_cast<std::size_t>(
               std::lround(static_cast<double>(config_.min_target_pixels) * scale)));
    targets_.clear();
    sightings_.clear();
    previous_regions_.clear();
    tracking_ = false;
    key_stamp_ns_.reset();
  }
  ++stats_.frames;
  learn_rays(frame);

  amplitude_.resize(n);
  const auto saturated = amplitude_to_8bit(frame.amplitude, config_.saturation, amplitude_);
  stats_.saturated_pixels += saturated;

  const std::int64_t previous_stamp = frames_.empty() ? 0 : frames_.back().stamp_ns;
  const bool has_previous = !frames_.empty();
  Frame& f = push_frame(frame.stamp_ns);
  f.world_T_camera = frame.world_T_camera;
  for (std::size_t i = 0; i < n; ++i) {
    const float d = frame.depth[i];
    const bool valid = finite_positive(d) && frame.amplitude[i] < config_.saturation &&
                       ray_known_[i] != 0 && std::isfinite(frame.x[i]);
    if (!valid) {
      stats_.invalid_pixels += finite_positive(d) ? 0U : 1U;
      f.depth_mm[i] = 0;
      continue;
    }
    const long mm = std::lround(static_cast<double>(d) * 1000.0);
    f.depth_mm[i] = static_cast<std::uint16_t>(std::clamp(mm, 1L, 65535L));
  }

  const bool flow_possible =
      has_previous && previous_amplitude_.size() == n &&
      static_cast<double>(frame.stamp_ns - previous_stamp) <= config_.max_frame_gap_s * kNsPerS;
  if (flow_possible) {
    flow_.resize(2 * n);
    flow_method_->compute(previous_amplitude_, amplitude_, width_, height_, flow_);
    for (std::size_t i = 0; i < 2 * n; ++i) {
      const float q = std::isfinite(flow_[i]) ? std::round(flow_[i] * kFlowScale) : 0.0F;
      f.flow_q[i] = static_cast<std::int16_t>(std::clamp(q, -32767.0F, 32767.0F));
    }
    f.has_flow = true;
  } else if (has_previous) {
    ++stats_.frame_gaps;
  }
  std::swap(previous_amplitude_, amplitude_);

  std::vector<TrackedRegion> regions;
  std::vector<std::uint8_t> propagated;
  if (tracking_ && frames_.size() >= 2) {
    splat(frames_[frames_.size() - 2], f, false);
    propagated = f.probability;
    regions = refine(f, metres_of(f), previous_regions_);
    previous_regions_ = regions;
  } else {
    propagated.assign(n, 0);
  }
  return answer(f, regions, std::move(propagated));
}

void Propagator::splat(const Frame& from, Frame& to, bool binarise) {
  const auto n = from.probability.size();
  if (!to.has_flow) {
    // No flow across a gap: the map stays where it was.
    to.probability = from.probability;
    to.label = from.label;
    return;
  }
  // The accumulators stay zero between calls: only the pixels a splat touches are written and
  // cleared again, so a person covering a tenth of the image costs a tenth of it (the work per
  // ground truth is this, once per buffered frame).
  if (weight_.size() != n) {
    weight_.assign(n, 0.0F);
    best_weight_.assign(n, 0.0F);
    best_label_.assign(n, 0);
  }
  touched_.clear();
  const int w = width_;
  const int h = height_;
  const auto add = [&](int x, int y, float weight, std::uint8_t label) {
    if (x < 0 || y < 0 || x >= w || y >= h || weight <= 0.0F) return;
    const auto j =
        static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    if (weight_[j] == 0.0F) touched_.push_back(static_cast<std::uint32_t>(j));
    weight_[j] += weight;
    if (weight > best_weight_[j]) {
      best_weight_[j] = weight;
      best_label_[j] = label;
    }
  };
  const std::uint8_t* const probability = from.probability.data();
  for (std::size_t i = 0; i < n; ++i) {
    // Eight empty pixels at a time.
    if (i + 8 <= n && i % 8 == 0) {
      std::uint64_t eight = 0;
      std::memcpy(&eight, probability + i, sizeof eight);
      if (eight == 0) {
        i += 7;
        continue;
      }
    }
    const std::uint8_t p = probability[i];
    if (p == 0) continue;
    // Seed 000 section 3.4: each pixel's probability onto the four neighbours of its flowed
    // position, by bilinear weights (pixels outside the image lose theirs).
    const float fx = static_cast<float>(to.flow_q[2 * i]) / kFlowScale;
    const float fy = static_cast<float>(to.flow_q[2 * i + 1]) / kFlowScale;
    const float x = static_cast<float>(i % static_cast<std::size_t>(w)) + fx;
    const float y = static_cast<float>(row_of(i, w)) + fy;
    const float x0 = std::floor(x);
    const float y0 = std::floor(y);
    const float ax = x - x0;
    const float ay = y - y0;
    const auto ix = static_cast<int>(x0);
    const auto iy = static_cast<int>(y0);
    const auto pf = static_cast<float>(p);
    const std::uint8_t label = from.label[i];
    add(ix, iy, pf * (1 - ax) * (1 - ay), label);
    add(ix + 1, iy, pf * ax * (1 - ay), label);
    add(ix, iy + 1, pf * (1 - ax) * ay, label);
    add(ix + 1, iy + 1, pf * ax * ay, label);
  }
  std::fill(to.probability.begin(), to.probability.end(), 0);
  std::fill(to.label.begin(), to.label.end(), 0);
  const float threshold = static_cast<float>(config_.probability_threshold * 255.0);
  for (const auto j : touched_) {
    const float v = std::min(weight_[j], 255.0F);
    to.probability[j] =
        binarise ? (v >= threshold ? 255 : 0) : static_cast<std::uint8_t>(std::lround(v));
    to.label[j] = to.probability[j] > 0 ? best_label_[j] : 0;
    weight_[j] = 0.0F;
    best_weight_[j] = 0.0F;
    best_label_[j] = 0;
  }
}

std::vector<Propagator::TrackedRegion> Propagator::refine(
    Frame& frame, std::span<const float> depth_m, const std::vector<TrackedRegion>& previous) {
  const auto n = frame.probability.size();
  const int w = width_;
  const int h = height_;
  foreground_.resize(n);
  background_->foreground(depth_m, foreground_);
  seed_predicted_targets(frame, depth_m);

  // Seed 000 section 3.5.1: binarise, connected regions (8-connected).
  const std::uint8_t threshold = found_at_;
  region_of_.assign(n, -1);
  struct Region {
    std::vector<std::uint32_t> pixels;
    std::vector<std::uint32_t> votes;  // per label
    std::uint8_t label = 0;
    std::uint32_t seed = 0;
    bool seeded = false;
  };
  std::vector<Region> regions;
  const std::size_t labels = targets_.size() + 1;
  for (std::size_t start = 0; start < n; ++start) {
    if (region_of_[start] >= 0 || frame.probability[start] < threshold) continue;
    Region r;
    r.votes.assign(labels, 0);
    const auto index = static_cast<std::int32_t>(regions.size());
    stack_.clear();
    stack_.push_back(static_cast<std::uint32_t>(start));
    region_of_[start] = index;
    while (!stack_.empty()) {
      const auto i = stack_.back();
      stack_.pop_back();
      r.pixels.push_back(i);
      if (frame.label[i] < labels) ++r.votes[frame.label[i]];
      const int x = static_cast<int>(i % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(i / static_cast<std::uint32_t>(w));
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          const int ny = y + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const auto j = static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) +
                         static_cast<std::size_t>(nx);
          if (region_of_[j] >= 0 || frame.probability[j] < threshold) continue;
          region_of_[j] = index;
          stack_.push_back(static_cast<std::uint32_t>(j));
        }
      }
    }
    regions.push_back(std::move(r));
  }

  // Each region's seed: the foreground pixel of the region nearest its centre of mass. A region
  // with no foreground pixel lies on the background model: a false positive.
  for (auto& r : regions) {
    if (r.pixels.size() < min_region_pixels_) continue;
    double sx = 0, sy = 0;
    for (const auto i : r.pixels) {
      sx += static_cast<double>(i % static_cast<std::uint32_t>(w));
      sy += static_cast<double>(row_of(i, w));
    }
    const double cx = sx / static_cast<double>(r.pixels.size());
    const double cy = sy / static_cast<double>(r.pixels.size());
    double best = std::numeric_limits<double>::infinity();
    for (const auto i : r.pixels) {
      if (foreground_[i] == 0 || !std::isfinite(depth_m[i])) continue;
      const double ex = static_cast<double>(i % static_cast<std::uint32_t>(w)) - cx;
      const double ey = static_cast<double>(row_of(i, w)) - cy;
      if (ex * ex + ey * ey < best) {
        best = ex * ex + ey * ey;
        r.seed = i;
        r.seeded = true;
      }
    }
    // The label most of the region's propagated pixels carry (0 only when none carries one).
    std::uint32_t most = 0;
    for (std::size_t l = 1; l < labels; ++l) {
      if (r.votes[l] > most) {
        most = r.votes[l];
        r.label = static_cast<std::uint8_t>(l);
      }
    }
  }

  // Flood fill on depth from every seed at once (breadth first, so that two touching people
  // split between their seeds), through foreground pixels whose depth steps by less than
  // flood_step_m; then the region's own foreground pixels that the fill did not reach.
  std::vector<std::int32_t>& owner = region_of_;
  owner.assign(n, -1);
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  for (std::size_t k = 0; k < regions.size(); ++k) {
    if (!regions[k].seeded) continue;
    owner[regions[k].seed] = static_cast<std::int32_t>(k);
    queue.push_back(regions[k].seed);
  }
  const auto step = static_cast<float>(config_.flood_step_m);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto i = queue[head];
    const int x = static_cast<int>(i % static_cast<std::uint32_t>(w));
    const int y = static_cast<int>(i / static_cast<std::uint32_t>(w));
    const std::array<std::array<int, 2>, 4> neighbours{
        {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}}};
    for (const auto& [nx, ny] : neighbours) {
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const auto j =
          static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx);
      // Only pixels nearer than a known background: one never learned (the floor where a person
      // stood through every key frame so far) may be floor, and the fill would run over it.
      if (owner[j] >= 0 || foreground_[j] != DepthBackgroundModel::kForeground ||
          !std::isfinite(depth_m[j])) {
        continue;
      }
      if (std::fabs(depth_m[j] - depth_m[i]) >= step) continue;
      owner[j] = owner[i];
      queue.push_back(static_cast<std::uint32_t>(j));
    }
  }
  for (std::size_t k = 0; k < regions.size(); ++k) {
    if (!regions[k].seeded) continue;
    for (const auto i : regions[k].pixels) {
      if (owner[i] < 0 && foreground_[i] != 0 && std::isfinite(depth_m[i])) {
        owner[i] = static_cast<std::int32_t>(k);
      }
    }
  }

  // The refined regions' features (3.5.2): 2-D centre and area, 3-D centre (world).
  std::vector<TrackedRegion> refined(regions.size());
  std::vector<Eigen::Vector3f> sums(regions.size(), Eigen::Vector3f::Zero());
  std::vector<Eigen::Vector2f> image_sums(regions.size(), Eigen::Vector2f::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    if (owner[i] < 0) continue;
    const auto k = static_cast<std::size_t>(owner[i]);
    ++refined[k].pixels;
    sums[k] += point_of(frame, i);
    image_sums[k] += Eigen::Vector2f(static_cast<float>(i % static_cast<std::size_t>(w)),
                                     static_cast<float>(row_of(i, w)));
  }
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < regions.size(); ++k) {
    refined[k].label = regions[k].label;
    if (refined[k].pixels < min_region_pixels_) {
      if (!regions[k].pixels.empty()) ++stats_.regions_rejected;
      continue;
    }
    const auto count = static_cast<float>(refined[k].pixels);
    refined[k].image_centre = image_sums[k] / count;
    refined[k].camera_centroid = sums[k] / count;
    refined[k].centroid = frame.world_T_camera * refined[k].camera_centroid;
    candidates.push_back(k);
  }

  // Seed 000 section 3.5.2, per target: each region carries the label most of its propagated
  // pixels carry. A target's main region is the one most similar to that target's region in the
  // previous frame (2-D centre and area, 3-D centre; the largest when there is none), each region
  // used once; its other regions are kept only as parts of the same body (centres within
  // target_radius_m: a leg seen apart from the other at the image's edge), the rest are outliers
  // (probability carried onto a robot or a trolley). Regions without a label are outliers too.
  const float diagonal = std::hypot(static_cast<float>(w), static_cast<float>(h));
  const auto similarity = [&](const TrackedRegion& a, const TrackedRegion& b) {
    const float image = (a.image_centre - b.image_centre).norm() / diagonal;
    const float area = std::fabs(
        std::log(static_cast<float>(b.pixels) / static_cast<float>(std::max(a.pixels, 1U))));
    const float space = (a.centroid - b.centroid).norm() / 0.5F;
    return image + area + space;
  };
  std::vector<std::int32_t> target_of(regions.size(), -1);  // output slot per region
  std::vector<TrackedRegion> out;
  for (std::size_t label = 1; label <= targets_.size(); ++label) {
    std::vector<std::size_t> group;
    for (const auto k : candidates) {
      if (refined[k].label == label) group.push_back(k);
    }
    if (group.empty()) continue;
    const auto before = std::find_if(previous.begin(), previous.end(),
                                     [&](const TrackedRegion& r) { return r.label == label; });
    const auto main =
        *std::min_element(group.begin(), group.end(), [&](std::size_t a, std::size_t b) {
          if (before != previous.end()) {
            return similarity(*before, refined[a]) < similarity(*before, refined[b]);
          }
          return refined[a].pixels > refined[b].pixels;
        });
    const auto slot = static_cast<std::int32_t>(out.size());
    TrackedRegion merged;
    merged.label = static_cast<std::uint8_t>(label);
    Eigen::Vector3f camera_sum = Eigen::Vector3f::Zero();
    Eigen::Vector2f image_sum = Eigen::Vector2f::Zero();
    for (const auto k : group) {
      const bool part = k == main || (refined[k].centroid - refined[main].centroid).norm() <=
                                         static_cast<float>(config_.target_radius_m);
      if (!part) {
        ++stats_.regions_rejected;
        continue;
      }
      target_of[k] = slot;
      const auto count = static_cast<float>(refined[k].pixels);
      merged.pixels += refined[k].pixels;
      camera_sum += refined[k].camera_centroid * count;
      image_sum += refined[k].image_centre * count;
    }
    const auto total = static_cast<float>(merged.pixels);
    merged.camera_centroid = camera_sum / total;
    merged.centroid = frame.world_T_camera * merged.camera_centroid;
    merged.image_centre = image_sum / total;
    out.push_back(merged);
  }
  for (const auto k : candidates) {
    if (refined[k].label == 0 || refined[k].label > targets_.size()) ++stats_.regions_rejected;
  }

  // The extended tracking map replaces the propagated one: it is what the next frame starts from.
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t s = owner[i] >= 0 ? target_of[static_cast<std::size_t>(owner[i])] : -1;
    frame.probability[i] = s >= 0 ? 255 : 0;
    frame.label[i] = s >= 0 ? out[static_cast<std::size_t>(s)].label : 0;
    // region_of_ doubles as the answer's mask source: the output slot, or -1.
    owner[i] = s;
  }
  return out;
}

Eigen::Vector3f Propagator::velocity_of(std::uint32_t id, std::int64_t stamp_ns) const {
  // From the sighting 0.3 to 1 s before: ground truth 0.2 s apart moves by a few centimetres,
  // and a swinging arm moves the centroid as much.
  const auto it = sightings_.find(id);
  if (it == sightings_.end() || it->second.empty()) return Eigen::Vector3f::Zero();
  const auto& newest = it->second.back();
  for (const auto& s : it->second) {
    const double dt = static_cast<double>(stamp_ns - s.stamp_ns) / kNsPerS;
    if (dt > 1.0 || dt < 0.3) continue;
    Eigen::Vector3f v =
        (newest.centroid - s.centroid) /
        static_cast<float>(static_cast<double>(newest.stamp_ns - s.stamp_ns) / kNsPerS);
    constexpr float kTopSpeed = 2.5F;  // m/s: a brisk walk, not a run
    if (v.norm() > kTopSpeed) v *= kTopSpeed / v.norm();
    return v;
  }
  return Eigen::Vector3f::Zero();
}

void Propagator::seed_predicted_targets(Frame& frame, std::span<const float> depth_m) {
  if (config_.entry_prediction_s <= 0) return;
  // The predicted boxes of the targets within entry_prediction_s of their sighting, by label.
  std::vector<std::pair<std::uint8_t, Eigen::AlignedBox3f>> boxes;
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const auto& t = targets_[k];
    const double dt = static_cast<double>(frame.stamp_ns - t.stamp_ns) / kNsPerS;
    if (dt < 0 || dt > config_.entry_prediction_s) continue;
    const Eigen::Vector3f shift = t.velocity * static_cast<float>(dt);
    const auto margin = static_cast<float>(config_.entry_margin_m) + 0.25F * shift.norm();
    Eigen::AlignedBox3f box(t.box.min() + shift, t.box.max() + shift);
    box.min().array() -= margin;
    box.max().array() += margin;
    boxes.emplace_back(static_cast<std::uint8_t>(k + 1), box);
  }
  if (boxes.empty()) return;
  // Only targets that no pixel of the frame carries.
  const auto n = frame.probability.size();
  std::vector<std::uint8_t> carried(targets_.size() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (frame.probability[i] >= found_at_ && frame.label[i] < carried.size()) {
      carried[frame.label[i]] = 1;
    }
  }
  std::erase_if(boxes, [&](const auto& b) { return carried[b.first] != 0; });
  if (boxes.empty()) return;
  bool seeded = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (foreground_[i] != DepthBackgroundModel::kForeground || !std::isfinite(depth_m[i]) ||
        frame.probability[i] >= found_at_) {
      continue;
    }
    const Eigen::Vector3f p = frame.world_T_camera * point_of(frame, i);
    // The first target (by label) whose box holds the point gets it.
    for (const auto& [label, box] : boxes) {
      if (!box.contains(p)) continue;
      frame.probability[i] = 255;
      frame.label[i] = label;
      seeded = true;
      break;
    }
  }
  if (seeded) ++stats_.entries_predicted;
}

Segmentation Propagator::answer(const Frame& frame, const std::vector<TrackedRegion>& regions,
                                std::vector<std::uint8_t> probability) const {
  Segmentation s;
  s.stamp_ns = frame.stamp_ns;
  s.width = width_;
  s.height = height_;
  s.probability = std::move(probability);
  s.tracking = tracking_;
  s.ground_truth_stamp_ns = key_stamp_ns_;
  const auto n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  s.mask.assign(n, 0);
  s.regions.resize(regions.size());
  std::vector<Eigen::Vector3f> low(regions.size(),
                                   Eigen::Vector3f::Constant(std::numeric_limits<float>::max()));
  std::vector<Eigen::Vector3f> high(regions.size(),
                                    Eigen::Vector3f::Constant(-std::numeric_limits<float>::max()));
  if (!regions.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t k = region_of_[i];
      if (k < 0) continue;
      const auto ku = static_cast<std::size_t>(k);
      s.mask[i] = static_cast<std::uint8_t>(k + 1);
      const Eigen::Vector3f p = point_of(frame, i);
      s.points.push_back(p);
      low[ku] = low[ku].cwiseMin(p);
      high[ku] = high[ku].cwiseMax(p);
    }
  }
  for (std::size_t k = 0; k < regions.size(); ++k) {
    auto& r = s.regions[k];
    const auto label = regions[k].label;
    r.target_id = label > 0 && label <= targets_.size() ? targets_[label - 1U].id : 0;
    r.centroid = regions[k].camera_centroid;
    r.size = regions[k].pixels > 0 ? Eigen::Vector3f(high[k] - low[k]) : Eigen::Vector3f::Zero();
    r.pixel_count = regions[k].pixels;
    r.image_centre = regions[k].image_centre;
  }
  return s;
}

GroundTruthResult Propagator::on_ground_truth(std::int64_t stamp_ns,
                                              const std::vector<GroundTruthPerson>& people) {
  ++stats_.ground_truths;
  if (frames_.empty()) {
    ++stats_.ground_truth_unmatched;
    return GroundTruthResult::kNoFrames;
  }
  const auto tolerance = static_cast<std::int64_t>(config_.match_tolerance_s * kNsPerS);
  if (stamp_ns > frames_.back().stamp_ns + tolerance) {
    ++stats_.ground_truth_future;
    stats_.last_ground_truth_skew_s =
        static_cast<double>(stamp_ns - frames_.back().stamp_ns) / kNsPerS;
    return GroundTruthResult::kFromTheFuture;
  }
  if (stamp_ns < frames_.front().stamp_ns - tolerance) {
    ++stats_.ground_truth_too_old;
    return GroundTruthResult::kOlderThanBuffer;
  }
  // The buffered frame with the closest stamp.
  const auto after =
      std::lower_bound(frames_.begin(), frames_.end(), stamp_ns,
                       [](const Frame& f, std::int64_t t) { return f.stamp_ns < t; });
  auto key = after == frames_.end() ? std::prev(after) : after;
  if (after != frames_.begin() && after != frames_.end() &&
      stamp_ns - std::prev(after)->stamp_ns < after->stamp_ns - stamp_ns) {
    key = std::prev(after);
  }
  if (std::llabs(key->stamp_ns - stamp_ns) > tolerance) {
    ++stats_.ground_truth_unmatched;
    return GroundTruthResult::kNoMatch;
  }
  if (config_.max_ground_truth_hz > 0 && last_applied_ns_ &&
      std::llabs(key->stamp_ns - *last_applied_ns_) <
          static_cast<std::int64_t>(kNsPerS / config_.max_ground_truth_hz)) {
    ++stats_.ground_truth_thinned;
    return GroundTruthResult::kThinned;
  }
  last_applied_ns_ = key->stamp_ns;
  ++stats_.ground_truth_applied;
  Frame& f = *key;
  const auto n = f.probability.size();
  // What this frame's map held before: people the ground truth covers only in part (one
  // camera's view of them) were found whole by the refinement, and the background must not
  // learn the rest of them.
  std::vector<std::uint8_t> found_before(n, 0);
  for (std::size_t i = 0; i < n; ++i) found_before[i] = f.probability[i] >= found_at_ ? 1 : 0;
  f.label.assign(n, 0);  // the probability follows the labels below

  // The ground truth in this frame's camera, downsampled, each point with its person.
  const Eigen::Isometry3f camera_T_world = f.world_T_camera.inverse();
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint8_t> owner;
  Eigen::AlignedBox3f box;
  const std::size_t persons = std::min<std::size_t>(people.size(), 254);
  for (std::size_t k = 0; k < persons; ++k) {
    std::vector<Eigen::Vector3f> local;
    local.reserve(people[k].points.size());
    for (const auto& p : people[k].points) local.push_back(camera_T_world * p);
    if (config_.ground_truth_voxel_m > 0) {
      local = geometry::voxel_grid(local, static_cast<float>(config_.ground_truth_voxel_m)).points;
    }
    for (const auto& p : local) {
      if (!p.allFinite()) continue;
      points.push_back(p);
      owner.push_back(static_cast<std::uint8_t>(k + 1));
      box.extend(p);
    }
  }
  std::vector<std::uint32_t> matched(persons + 1, 0);
  if (points.empty()) {
    ++stats_.ground_truth_empty;
  } else {
    const geometry::KdTree tree(points);
    const auto r = static_cast<float>(config_.distance_m);
    box.min().array() -= r;
    box.max().array() += r;
    const float r2 = r * r;
    for (std::size_t i = 0; i < n; ++i) {
      if (f.depth_mm[i] == 0) continue;
      const Eigen::Vector3f p = point_of(f, i);
      if (!box.contains(p)) continue;
      std::uint32_t nearest = 0;
      float d2 = 0;
      if (!tree.nearest(p, nearest, d2) || d2 > r2) continue;
      f.label[i] = owner[nearest];
      ++matched[owner[nearest]];
    }
  }
  // The targets: people this camera sees (section 3.4, "the current total number of tracked
  // targets is determined based on the ground truth frame").
  // A person with fewer correspondences marks no pixel of the key frame; with
  // entry_prediction_s they stay targets, predicted on until they are in view.
  targets_.clear();
  std::vector<std::uint8_t> relabel(persons + 1, 0);
  for (const bool in_view : {true, false}) {
    for (std::size_t k = 1; k <= persons; ++k) {
      if ((matched[k] >= min_target_pixels_) != in_view || targets_.size() >= 254) continue;
      if (!in_view && (config_.entry_prediction_s <= 0 || people[k - 1].points.empty())) continue;
      Target t;
      t.id = people[k - 1].id;
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      std::size_t count = 0;
      for (const auto& p : people[k - 1].points) {
        if (!p.allFinite()) continue;
        t.box.extend(p);
        sum += p;
        ++count;
      }
      if (count == 0) continue;
      t.stamp_ns = stamp_ns;
      auto& seen = sightings_[t.id];
      if (seen.empty() || seen.back().stamp_ns < stamp_ns) {
        seen.push_back({stamp_ns, sum / static_cast<float>(count)});
      }
      t.velocity = velocity_of(t.id, stamp_ns);
      targets_.push_back(t);
      if (in_view) relabel[k] = static_cast<std::uint8_t>(targets_.size());
    }
  }
  for (auto it = sightings_.begin(); it != sightings_.end();) {
    auto& seen = it->second;
    while (!seen.empty() &&
           seen.front().stamp_ns < stamp_ns - 2 * static_cast<std::int64_t>(kNsPerS)) {
      seen.pop_front();
    }
    it = seen.empty() ? sightings_.erase(it) : std::next(it);
  }
  for (std::size_t i = 0; i < n; ++i) {
    f.label[i] = relabel[f.label[i]];
    f.probability[i] = f.label[i] > 0 ? 255 : 0;
  }

  // Seed 000 section 3.2: the background learns this frame's depth, the humans masked (grown a
  // little: their edges mix person and background): those of the ground truth and those the
  // map had found in this frame.
  {
    std::vector<std::uint8_t> exclude(n, 0);
    const int grow = static_cast<int>(config_.exclusion_dilation_px);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                       static_cast<std::size_t>(x);
        if (f.label[i] == 0 && found_before[i] == 0) continue;
        for (int yy = std::max(0, y - grow); yy <= std::min(height_ - 1, y + grow); ++yy) {
          for (int xx = std::max(0, x - grow); xx <= std::min(width_ - 1, x + grow); ++xx) {
            exclude[static_cast<std::size_t>(yy) * static_cast<std::size_t>(width_) +
                    static_cast<std::size_t>(xx)] = 1;
          }
        }
      }
    }
    background_->update(metres_of(f), exclude);
  }
  tracking_ = true;
  key_stamp_ns_ = f.stamp_ns;

  // Forward through the buffer to the newest frame (3.1.2): the work grows with the delay.
  // Every refine_interval_s of buffered frames the map is refined as a live frame's would be, so
  // that the errors of hundreds of flow fields in a row do not carry it off the person.
  std::vector<TrackedRegion> chain;
  std::int64_t refined_at = f.stamp_ns;
  const auto interval = static_cast<std::int64_t>(config_.refine_interval_s * kNsPerS);
  for (auto it = std::next(key); it != frames_.end(); ++it) {
    splat(*std::prev(it), *it, config_.binarise_propagation);
    ++stats_.propagated_frames;
    if (interval > 0 && it->stamp_ns - refined_at >= interval && std::next(it) != frames_.end()) {
      chain = refine(*it, metres_of(*it), chain);
      refined_at = it->stamp_ns;
      ++stats_.propagated_refinements;
    }
  }
  if (!chain.empty()) previous_regions_ = chain;
  return GroundTruthResult::kApplied;
}

}  // namespace ptg::tof
