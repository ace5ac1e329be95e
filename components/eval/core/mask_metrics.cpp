#include "components/eval/core/mask_metrics.hpp"

#include <stdexcept>
#include <string>

#include "components/eval/core/detail.hpp"

namespace ptg::eval {
namespace {

std::string size_text(const MaskView& mask) {
  return std::to_string(mask.width) + "x" + std::to_string(mask.height);
}

void require_consistent(const MaskView& mask, const char* which) {
  if (mask.labels.size() == mask.width * mask.height) return;
  throw std::invalid_argument("pteval: the " + std::string(which) + " mask is " + size_text(mask) +
                              " but holds " + std::to_string(mask.labels.size()) + " labels");
}

}  // namespace

double PixelCounts::precision() const {
  return detail::ratio(tp, tp + fp);
}
double PixelCounts::recall() const {
  return detail::ratio(tp, tp + fn);
}

PixelCounts count_pixels(const MaskView& estimated, const MaskView& truth) {
  if (estimated.width != truth.width || estimated.height != truth.height) {
    throw std::invalid_argument("pteval: mask sizes differ: estimated " + size_text(estimated) +
                                ", truth " + size_text(truth));
  }
  require_consistent(estimated, "estimated");
  require_consistent(truth, "truth");
  PixelCounts counts;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    const bool human_estimated = estimated.labels[i] > 0;
    const bool human_truth = truth.labels[i] > 0;
    counts.tp += (human_estimated && human_truth) ? 1 : 0;
    counts.fp += (human_estimated && !human_truth) ? 1 : 0;
    counts.fn += (!human_estimated && human_truth) ? 1 : 0;
  }
  return counts;
}

void MaskScorer::add(std::int64_t stamp_ns, const MaskView& estimated, const MaskView& truth) {
  const PixelCounts counts = count_pixels(estimated, truth);
  metrics_.total.tp += counts.tp;
  metrics_.total.fp += counts.fp;
  metrics_.total.fn += counts.fn;
  metrics_.per_frame.push_back({stamp_ns, counts});
}

}  // namespace ptg::eval
