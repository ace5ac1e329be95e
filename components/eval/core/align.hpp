// Truth and tracker output are sampled at different instants (the simulator's ticks, the
// tracker's ticks minus its reorder window): pteval pairs each tracker sample with the truth
// interpolated at its stamp, so that a tracker is not charged for the sampling offset.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "components/eval/core/tracking_metrics.hpp"

namespace ptg::eval {

// How far from a truth sample a tracker sample may lie and still be scored: two periods of the
// simulator's 30 Hz truth, so that one lost truth message does not drop a frame.
inline constexpr std::int64_t kTruthGapNs = 70'000'000;

// The objects of one message of a stream, at its stamp.
struct Sample {
  std::int64_t stamp_ns = 0;
  std::vector<Object> objects;
};

// One Frame per hypothesis sample that has truth within `max_gap_ns` on either side; the truth
// is interpolated linearly between its two neighbouring samples (an id present in one of them
// only counts when the stamp is on its side of the midpoint). Both inputs in any order.
std::vector<Frame> align(std::vector<Sample> truth, std::vector<Sample> hypotheses,
                         std::int64_t max_gap_ns);

}  // namespace ptg::eval
