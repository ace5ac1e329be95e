// Accuracy of people-flow counting against labelled crossings, with the definitions of seed 003
// section 2.8.2: true positives, false negatives, false positives (no true negatives), then
// precision, recall and accuracy, for A->B, B->A and both together. Plain C++.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ptg::eval {

enum class FlowDirection { kAToB, kBToA };

// One crossing: a person entering or leaving, as counter.flow reports it or as labelled.
struct FlowEvent {
  std::uint32_t track_id = 0;  // informative only: truth and tracker ids are not comparable
  FlowDirection direction = FlowDirection::kAToB;
  std::int64_t stamp_ns = 0;
};

// Ratios are NaN where their denominator is 0 (e.g. precision with no detection at all).
struct FlowScores {
  std::size_t tp = 0;      // detected events paired with a truth event
  std::size_t fn = 0;      // truth events left unpaired
  std::size_t fp = 0;      // detected events left unpaired
  double precision = 0.0;  // TP / (TP + FP)
  double recall = 0.0;     // TP / (TP + FN)
  double accuracy = 0.0;   // TP / (TP + FN + FP), seed 003's main measure
};

struct FlowMetrics {
  std::int64_t tolerance_ns = 0;
  FlowScores a_to_b;
  FlowScores b_to_a;
  FlowScores both;  // the sums of the two directions' counts, ratios recomputed
};

inline constexpr std::int64_t kDefaultFlowToleranceNs = 2'000'000'000;

// A detected event matches a truth event of the same direction with |dt| <= tolerance_ns; the
// pairing is one-to-one, the most pairs possible, then the least total |dt| (hungarian).
// Throws std::invalid_argument for a negative tolerance. Events need not be sorted.
FlowMetrics score_flow(std::span<const FlowEvent> truth, std::span<const FlowEvent> detected,
                       std::int64_t tolerance_ns = kDefaultFlowToleranceNs);

}  // namespace ptg::eval
