// Per-pixel accuracy of a human segmentation (tof.propagator's mask) against the simulator's
// truth mask: "human" is any label k > 0, whichever target it belongs to. Counts accumulate over
// frames, and each frame's own values are kept so that a caller can plot them. Plain C++.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ptg::eval {

// A width x height label image, row-major: 0 background, k > 0 a target. Does not own pixels.
struct MaskView {
  std::size_t width = 0;
  std::size_t height = 0;
  std::span<const std::uint8_t> labels;
};

// Pixel counts of "human" (estimated vs truth); ratios are NaN where their denominator is 0.
struct PixelCounts {
  std::uint64_t tp = 0;      // human in both
  std::uint64_t fp = 0;      // human in the estimate only
  std::uint64_t fn = 0;      // human in the truth only
  double precision() const;  // TP / (TP + FP)
  double recall() const;     // TP / (TP + FN)
};

struct MaskFrameScore {
  std::int64_t stamp_ns = 0;
  PixelCounts counts;
};

struct MaskMetrics {
  PixelCounts total;  // summed over the frames: precision and recall of all pixels together
  std::vector<MaskFrameScore> per_frame;  // in the order added
};

// Throws std::invalid_argument when the two masks differ in size (the message names both) or
// when a mask's labels do not hold width * height values.
PixelCounts count_pixels(const MaskView& estimated, const MaskView& truth);

// Accumulates frame after frame, so that a long recording is scored without keeping its masks.
class MaskScorer {
 public:
  void add(std::int64_t stamp_ns, const MaskView& estimated, const MaskView& truth);
  const MaskMetrics& metrics() const { return metrics_; }

 private:
  MaskMetrics metrics_;
};

}  // namespace ptg::eval
