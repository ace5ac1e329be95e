// The ToF propagator's background model (seed 000 section 3.2): a per-pixel Gaussian mixture on
// depth images with an adaptive number of components per pixel (Z. Zivkovic, "Improved adaptive
// Gaussian mixture model for background subtraction", ICPR 2004; Z. Zivkovic and F. van der
// Heijden, "Efficient adaptive density estimation per image pixel for the task of background
// subtraction", Pattern Recognition Letters 27, 2006), with the paper's two changes to it:
//
// 1. Masked update: update() skips the pixels an exclusion mask marks (the tracked humans of a
//    ground-truth key frame), so a person who stands still is never absorbed into the background,
//    which a plain GMM does after a fraction of its history.
// 2. Maintenance and detection split: update() only learns, foreground() only classifies and is
//    const. The propagator learns on delayed key frames and queries on every new ToF frame, so
//    the two run on different frames at different rates.
//
// OpenCV's MOG2 has neither (its apply() always does both, over the whole image), hence this
// class. Depth is one channel in metres; NaN, infinities and values <= 0 are no measurement.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ptg::tof {

struct BackgroundConfig {
  // Components per pixel, at most (Zivkovic's M). 1..16.
  int max_components = 4;
  // Learning rate alpha = max(1 / history, 1 / (n + 1)) with n the pixel's own update count
  // before this update: the first update gives its sample weight 1 and the early ones average, so
  // a model is usable after one frame instead of after `history` frames.
  double history = 200;
  // A sample belongs to (updates) the heaviest component within this many sigma (Zivkovic's
  // Tg = match_sigmas^2 = 9); otherwise it starts a new component.
  double match_sigmas = 3.0;
  // A sample is background within this many sigma of a background component (Zivkovic's
  // Tb = background_sigmas^2 = 16).
  double background_sigmas = 4.0;
  // Zivkovic's 1 - cf: the heaviest components whose weights first sum past this are the
  // background; the rest are transient (a person walking through). (0, 1].
  double background_ratio = 0.9;
  // Zivkovic's cT: every update lowers every weight by alpha * cT and drops the components whose
  // weight falls to 0 or below, which is what adapts the number of components. [0, 1).
  double complexity_prior = 0.05;
  // Sigma of a new component, and the limits of every component's sigma (the lower one keeps a
  // perfectly still pixel from turning its sensor noise into foreground).
  double initial_sigma_m = 0.05;
  double min_sigma_m = 0.01;
  double max_sigma_m = 0.5;
  // true: foreground only where the sample matches no background component and lies in front of
  // (nearer than) at least one of them by more than the threshold: people stand in front of the
  // background, and a ToF camera sees the nearest surface. A sample behind every background
  // surface (a door opened onto the corridor, multipath) is background. false: symmetric test.
  bool closer_only = true;

  // One human-readable line per bad value, naming the field; empty when the config is usable.
  std::vector<std::string> problems() const;
};

class DepthBackgroundModel {
 public:
  struct Stats {
    std::uint64_t updates = 0;           // update() calls
    std::uint64_t updated_samples = 0;   // pixels learned from
    std::uint64_t invalid_samples = 0;   // no measurement (not excluded), skipped
    std::uint64_t excluded_samples = 0;  // masked out (counted here even if also invalid)
  };
  // One mixture component, for inspection.
  struct Component {
    float weight = 0;  // the components of a pixel sum to 1
    float mean_m = 0;
    float sigma_m = 0;
  };

  // Throws std::invalid_argument naming the bad sizes or listing config.problems().
  DepthBackgroundModel(int width, int height, const BackgroundConfig& config = {});

  // Maintenance (learning only). depth: width * height metres, row-major. exclude: empty (learn
  // everywhere) or width * height bytes, nonzero = leave that pixel's model untouched.
  // Throws std::invalid_argument on a size mismatch, naming expected and actual sizes.
  void update(std::span<const float> depth, std::span<const std::uint8_t> exclude = {});

  // Detection only: out[i] = kForeground, kBackground, or kUnknown for a pixel without a component
  // yet (never learned): nonzero is foreground, so a pixel excluded from the start still keeps
  // its person, and kUnknown lets a caller tell "nearer than the background" from "no background
  // known". A pixel never learned whose unmasked updates measured nothing there (no return:
  // beyond the range, a dark or glancing surface) is kForeground when it measures something:
  // whatever is there now is nearer than the background. No measurement -> kBackground. Throws
  // std::invalid_argument on a size mismatch.
  static constexpr std::uint8_t kBackground = 0;
  static constexpr std::uint8_t kForeground = 1;
  static constexpr std::uint8_t kUnknown = 2;
  void foreground(std::span<const float> depth, std::span<std::uint8_t> out) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const BackgroundConfig& config() const { return config_; }
  // How often that pixel was learned from (saturates at 2^32 - 1). Throws std::out_of_range.
  std::uint32_t updates(int x, int y) const;
  // Current number of components there. Throws std::out_of_range.
  int components(int x, int y) const;
  // Component k (0 = heaviest) of that pixel. Throws std::out_of_range, also for k >=
  // components(x, y).
  Component component(int x, int y, int k) const;
  const Stats& stats() const { return stats_; }
  // Forgets everything: no components, no updates, zero stats.
  void reset();

 private:
  std::size_t pixel(int x, int y) const;
  void learn(std::size_t p, float depth);
  bool is_foreground(std::size_t p, float depth) const;

  int width_;
  int height_;
  BackgroundConfig config_;
  std::size_t k_;  // max_components
  // Precomputed from config_ in single precision, the precision of the model.
  float inv_history_;
  float match2_;       // Tg
  float background2_;  // Tb
  float ratio_;
  float prior_;
  float initial_var_;
  float min_var_;
  float max_var_;

  // Structure of arrays, pixel-major (pixel p's components at p * k_ ... p * k_ + count_[p] - 1),
  // sorted by weight, heaviest first: the match and the background test both walk a pixel's
  // components in that order and stop early, on one or two cache lines.
  std::vector<float> weight_;
  std::vector<float> mean_;
  std::vector<float> var_;
  std::vector<std::uint8_t> count_;
  std::vector<std::uint32_t> updates_;
  std::vector<std::uint8_t> seen_empty_;  // an unmasked update had no measurement there
  Stats stats_;
};

}  // namespace ptg::tof
