// The equations are Zivkovic's (ICPR 2004, sections 3 and 4; the same recursions in Zivkovic and
// van der Heijden 2006, section 4), for one channel (depth) with an isotropic variance per
// component, written out at the lines that implement them. Nothing here comes from OpenCV.
#include "components/tof/core/background_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace ptg::tof {

namespace {

constexpr int kMaxComponents = 16;
// Pixels per model, at most: width * height * max_components floats must stay addressable and the
// sizes a caller can pass printable; 2^26 is a 8192 x 8192 camera.
constexpr long long kMaxPixels = 1LL << 26;

// A measurement, not NaN, not +-inf, not <= 0. NaN fails both comparisons.
bool valid(float d) {
  return d > 0.0f && d <= std::numeric_limits<float>::max();
}

void check_size(const char* what, std::size_t expected, std::size_t actual) {
  if (expected != actual) {
    throw std::invalid_argument("depth background model: " + std::string(what) + " has " +
                                std::to_string(actual) + " elements, expected " +
                                std::to_string(expected) + " (width * height)");
  }
}

}  // namespace

std::vector<std::string> BackgroundConfig::problems() const {
  std::vector<std::string> out;
  const auto positive = [&](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) out.push_back(std::string(name) + ": expected > 0");
  };
  if (max_components < 1 || max_components > kMaxComponents) {
    out.push_back("max_components: expected 1.." + std::to_string(kMaxComponents) + ", got " +
                  std::to_string(max_components));
  }
  if (!(history >= 1) || !std::isfinite(history)) {
    out.push_back("history: expected >= 1 (updates)");
  }
  positive(match_sigmas, "match_sigmas");
  positive(background_sigmas, "background_sigmas");
  if (!(background_ratio > 0 && background_ratio <= 1)) {
    out.push_back("background_ratio: expected in (0, 1]");
  }
  if (!(complexity_prior >= 0 && complexity_prior < 1)) {
    // cT >= 1 would drop even the component a sample just matched.
    out.push_back("complexity_prior: expected in [0, 1)");
  }
  positive(min_sigma_m, "min_sigma_m");
  positive(max_sigma_m, "max_sigma_m");
  positive(initial_sigma_m, "initial_sigma_m");
  if (min_sigma_m > max_sigma_m) out.push_back("min_sigma_m: expected <= max_sigma_m");
  if (initial_sigma_m < min_sigma_m || initial_sigma_m > max_sigma_m) {
    out.push_back("initial_sigma_m: expected in [min_sigma_m, max_sigma_m]");
  }
  return out;
}

DepthBackgroundModel::DepthBackgroundModel(int width, int height, const BackgroundConfig& config)
    : width_(width), height_(height), config_(config) {
  if (width <= 0 || height <= 0 || static_cast<long long>(width) * height > kMaxPixels) {
    throw std::invalid_argument("depth background model: width and height: expected > 0 and " +
                                std::to_string(kMaxPixels) + " pixels at most, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  if (const auto p = config_.problems(); !p.empty()) {
    std::string message = "depth background model:";
    for (const auto& line : p) message += " " + line + ";";
    throw std::invalid_argument(message);
  }
  k_ = static_cast<std::size_t>(config_.max_components);
  inv_history_ = static_cast<float>(1.0 / config_.history);
  match2_ = static_cast<float>(config_.match_sigmas * config_.match_sigmas);
  background2_ = static_cast<float>(config_.background_sigmas * config_.background_sigmas);
  ratio_ = static_cast<float>(config_.background_ratio);
  prior_ = static_cast<float>(config_.complexity_prior);
  initial_var_ = static_cast<float>(config_.initial_sigma_m * config_.initial_sigma_m);
  min_var_ = static_cast<float>(config_.min_sigma_m * config_.min_sigma_m);
  max_var_ = static_cast<float>(config_.max_sigma_m * config_.max_sigma_m);
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  weight_.assign(n * k_, 0.0f);
  mean_.assign(n * k_, 0.0f);
  var_.assign(n * k_, 0.0f);
  count_.assign(n, 0);
  updates_.assign(n, 0);
  seen_empty_.assign(n, 0);
}

void DepthBackgroundModel::reset() {
  std::fill(weight_.begin(), weight_.end(), 0.0f);
  std::fill(mean_.begin(), mean_.end(), 0.0f);
  std::fill(var_.begin(), var_.end(), 0.0f);
  std::fill(count_.begin(), count_.end(), std::uint8_t{0});
  std::fill(updates_.begin(), updates_.end(), 0U);
  std::fill(seen_empty_.begin(), seen_empty_.end(), std::uint8_t{0});
  stats_ = {};
}

std::size_t DepthBackgroundModel::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    throw std::out_of_range("depth background model: pixel (" + std::to_string(x) + ", " +
                            std::to_string(y) + ") outside " + std::to_string(width_) + " x " +
                            std::to_string(height_));
  }
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
         static_cast<std::size_t>(x);
}

std::uint32_t DepthBackgroundModel::updates(int x, int y) const {
  return updates_[pixel(x, y)];
}

int DepthBackgroundModel::components(int x, int y) const {
  return count_[pixel(x, y)];
}

DepthBackgroundModel::Component DepthBackgroundModel::component(int x, int y, int k) const {
  const std::size_t p = pixel(x, y);
  if (k < 0 || k >= count_[p]) {
    throw std::out_of_range("depth background model: component " + std::to_string(k) +
                            " of a pixel with " + std::to_string(count_[p]));
  }
  const std::size_t i = p * k_ + static_cast<std::size_t>(k);
  return {weight_[i], mean_[i], std::sqrt(var_[i])};
}

void DepthBackgroundModel::update(std::span<const float> depth,
                                  std::span<const std::uint8_t> exclude) {
  const std::size_t n = count_.size();
  check_size("depth", n, depth.size());
  if (!exclude.empty()) check_size("exclude mask", n, exclude.size());
  ++stats_.updates;
  std::uint64_t invalid = 0;
  std::uint64_t excluded = 0;
  // Two loops rather than one with an `exclude.empty()` test per pixel: the unmasked one is the
  // common case of a frame without tracked humans.
  if (exclude.empty()) {
    for (std::size_t p = 0; p < n; ++p) {
      if (valid(depth[p])) {
        learn(p, depth[p]);
      } else {
        ++invalid;
        seen_empty_[p] = 1;
      }
    }
  } else {
    for (std::size_t p = 0; p < n; ++p) {
      if (exclude[p] != 0) {
        ++excluded;
      } else if (valid(depth[p])) {
        learn(p, depth[p]);
      } else {
        ++invalid;
        seen_empty_[p] = 1;
      }
    }
  }
  stats_.invalid_samples += invalid;
  stats_.excluded_samples += excluded;
  stats_.updated_samples += n - invalid - excluded;
}

void DepthBackgroundModel::learn(std::size_t p, float x) {
  float* const w = weight_.data() + p * k_;
  float* const mu = mean_.data() + p * k_;
  float* const var = var_.data() + p * k_;
  const int count = count_[p];
  const std::uint32_t seen = updates_[p];

  // alpha = max(1/T, 1/(n+1)): the first sample gets weight 1 and the next ones a running
  // average until n + 1 reaches T, after which the model forgets at the constant rate 1/T.
  const float alpha = static_cast<float>(seen) + 1.0f >= config_.history
                          ? inv_history_
                          : 1.0f / (static_cast<float>(seen) + 1.0f);
  const float keep = 1.0f - alpha;
  const float prune = alpha * prior_;

  // Ownership o_m = 1 for the heaviest "close" component, D_m^2 = delta^2 / sigma_m^2 < Tg, 0 for
  // the others. The components are sorted by weight, so that is the first close one.
  int owner = -1;
  for (int k = 0; k < count; ++k) {
    const float d = x - mu[k];
    if (d * d < match2_ * var[k]) {
      owner = k;
      break;
    }
  }

  // Weights with the Dirichlet prior (Zivkovic 2004 section 4):
  //   pi_m <- pi_m + alpha (o_m - pi_m) - alpha cT,
  // components whose weight is no longer positive are dropped, the survivors compacted in place
  // (their order is kept: the update is monotone in pi_m for the non-owners).
  float sum = 0.0f;
  int kept = 0;
  int moved = -1;  // the one component that may now be out of order
  for (int k = 0; k < count; ++k) {
    float pi = keep * w[k] - prune;
    if (k == owner) {
      pi += alpha;
      // The owner's mean and variance (section 3), with delta_m = x - mu_m taken before either
      // changes:
      //   mu_m      <- mu_m + o_m (alpha / pi_m) delta_m
      //   sigma_m^2 <- sigma_m^2 + o_m (alpha / pi_m) (delta_m^2 - sigma_m^2)
      // pi_m is the updated weight, >= alpha (1 - cT); alpha / pi_m is capped at 1 so that the
      // prior cannot make a step overshoot the sample.
      const float rho = std::min(1.0f, alpha / pi);
      const float d = x - mu[k];
      mu[k] += rho * d;
      var[k] = std::clamp(var[k] + rho * (d * d - var[k]), min_var_, max_var_);
      moved = kept;
    } else if (pi <= 0.0f) {
      continue;
    }
    if (kept != k) {
      mu[kept] = mu[k];
      var[kept] = var[k];
    }
    w[kept] = pi;
    sum += pi;
    ++kept;
  }

  if (owner < 0) {
    // No close component: a new one with pi = alpha, mu = x, sigma = sigma_0; when all M are in
    // use, it replaces the lightest.
    if (kept == static_cast<int>(k_)) {
      --kept;
      sum -= w[kept];
    }
    w[kept] = alpha;
    mu[kept] = x;
    var[kept] = initial_var_;
    sum += alpha;
    moved = kept;
    ++kept;
  }

  // Renormalise (the prior takes alpha cT from every component, the drop takes whole weights).
  const float inv_sum = 1.0f / sum;
  for (int k = 0; k < kept; ++k) w[k] *= inv_sum;

  // Only the owner gained on the others (or the new component entered last), so one pass of
  // insertion upwards restores the order by weight.
  for (int k = moved; k > 0 && w[k] > w[k - 1]; --k) {
    std::swap(w[k], w[k - 1]);
    std::swap(mu[k], mu[k - 1]);
    std::swap(var[k], var[k - 1]);
  }

  count_[p] = static_cast<std::uint8_t>(kept);
  if (seen != std::numeric_limits<std::uint32_t>::max()) updates_[p] = seen + 1;
}

void DepthBackgroundModel::foreground(std::span<const float> depth,
                                      std::span<std::uint8_t> out) const {
  const std::size_t n = count_.size();
  check_size("depth", n, depth.size());
  check_size("foreground mask", n, out.size());
  for (std::size_t p = 0; p < n; ++p) {
    if (!valid(depth[p])) {
      out[p] = kBackground;
    } else if (count_[p] == 0) {
      out[p] = seen_empty_[p] != 0 ? kForeground : kUnknown;
    } else {
      out[p] = is_foreground(p, depth[p]) ? kForeground : kBackground;
    }
  }
}

bool DepthBackgroundModel::is_foreground(std::size_t p, float x) const {
  const int count = count_[p];
  if (count == 0) return true;
  const float* const w = weight_.data() + p * k_;
  const float* const mu = mean_.data() + p * k_;
  const float* const var = var_.data() + p * k_;
  // The background is the B heaviest components, B = argmin_b (sum_{m=1..b} pi_m > 1 - cf)
  // (Zivkovic 2004 section 3): component m is in it while the weights before it sum to at most
  // background_ratio. A sample is background within Tb of one of them.
  bool in_front = false;
  float before = 0.0f;
  for (int k = 0; k < count && before <= ratio_; ++k) {
    const float d = x - mu[k];
    if (d * d < background2_ * var[k]) return false;
    // Not within Tb, so d < 0 means nearer by more than the threshold.
    in_front = in_front || d < 0.0f;
    before += w[k];
  }
  return !config_.closer_only || in_front;
}

}  // namespace ptg::tof
