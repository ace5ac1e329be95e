// Multi-object tracking accuracy of floor tracks against ground truth, for pteval: CLEAR MOT
// (Bernardin & Stiefelhagen 2008), IDF1 (Ristani et al. 2016) and HOTA (Luiten et al. 2021).
// Plain C++; every optimal pairing goes through util::hungarian, like the tracker's own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ptg::eval {

// One person on the floor plane, in metres. Distances between objects are Euclidean in (x, y).
struct Object {
  std::uint32_t id = 0;
  double x = 0.0;
  double y = 0.0;
};

// What was true and what the tracker said at one instant. Frames are given in time order; the
// stamp is carried for plots and messages, the metrics only use the order.
struct Frame {
  std::int64_t stamp_ns = 0;
  std::vector<Object> truth;
  std::vector<Object> hypotheses;
};

// Every function below throws std::invalid_argument for a threshold that is not finite and > 0,
// or for an id repeated among the truth (or the hypotheses) of one frame.

// CLEAR MOT. Undefined ratios (no truth object at all, no match at all) are NaN.
struct ClearMot {
  double threshold_m = 0.0;  // a truth and a hypothesis match when their distance is <= this
  std::size_t frames = 0;
  std::size_t truth_objects = 0;       // sum over frames of the truth objects (MOTA's denominator)
  std::size_t hypothesis_objects = 0;  // sum over frames of the hypotheses
  std::size_t matches = 0;             // true positives, ID switches included
  std::size_t misses = 0;              // false negatives
  std::size_t false_positives = 0;
  std::size_t id_switches = 0;     // a truth matched to another hypothesis id than its last match
  std::size_t fragmentations = 0;  // tracked -> untracked -> tracked again, as py-motmetrics
  std::size_t truth_ids = 0;
  std::size_t hypothesis_ids = 0;
  std::size_t mostly_tracked = 0;     // truth ids matched in >= 80 % of the frames they appear in
  std::size_t partially_tracked = 0;  // 20 % .. 80 %
  std::size_t mostly_lost = 0;        // < 20 %
  double mota = 0.0;    // 1 - (misses + false positives + ID switches) / truth objects; <= 1
  double motp_m = 0.0;  // mean distance of the matches, metres: lower is better
};

// Per frame: keeps last frame's correspondences that are still within the threshold, pairs the
// rest by hungarian on distance, then counts.
ClearMot score_clear_mot(std::span<const Frame> frames, double threshold_m);

// One pair of the global identity matching, with the frames it covers (its share of IDTP).
struct IdentityMatch {
  std::uint32_t truth_id = 0;
  std::uint32_t hypothesis_id = 0;
  std::size_t frames = 0;
};

// IDF1 and its parts; ratios are NaN where their denominator is 0.
struct Idf1 {
  double threshold_m = 0.0;
  std::size_t idtp = 0;  // truth detections covered by the hypothesis matched to their identity
  std::size_t idfp = 0;  // hypothesis detections not covering their matched truth identity
  std::size_t idfn = 0;  // truth detections not covered by their matched hypothesis identity
  double idp = 0.0;      // IDTP / (IDTP + IDFP)
  double idr = 0.0;      // IDTP / (IDTP + IDFN)
  double idf1 = 0.0;     // 2 IDTP / (2 IDTP + IDFP + IDFN)
  std::vector<IdentityMatch> matches;  // by truth id
};

// One-to-one matching of truth ids to hypothesis ids over the whole sequence (either may stay
// unmatched) that minimises IDFN + IDFP, where a pair covers a frame when both are present and
// within the threshold.
Idf1 score_idf1(std::span<const Frame> frames, double threshold_m);

// HOTA's values at one localisation threshold alpha.
struct HotaAtAlpha {
  double alpha = 0.0;
  std::size_t tp = 0;
  std::size_t fn = 0;
  std::size_t fp = 0;
  double hota = 0.0;   // sqrt(DetA * AssA)
  double det_a = 0.0;  // TP / (TP + FN + FP)
  double ass_a = 0.0;  // mean over the TPs of TPA / (TPA + FNA + FPA); 0 without TP
  double loc_a = 0.0;  // mean similarity of the TPs; NaN without TP
};

// HOTA for points: similarity S = max(0, 1 - d / threshold). hota, det_a and ass_a are the
// means over the 19 alphas 0.05 .. 0.95; loc_a is the mean over the alphas that have a TP.
// All NaN when there is neither truth nor hypothesis.
struct Hota {
  double threshold_m = 0.0;  // distance at which the similarity reaches 0
  double hota = 0.0;
  double det_a = 0.0;
  double ass_a = 0.0;
  double loc_a = 0.0;
  std::vector<HotaAtAlpha> per_alpha;  // ascending alpha
};

// Per alpha and frame, hungarian pairs the most (truth, hypothesis) with S >= alpha and, among
// those pairings, prefers the pairs of highest potential association score, then of highest
// similarity (Luiten et al. 2021, section 5).
Hota score_hota(std::span<const Frame> frames, double threshold_m);

// The three measures of a tracker at one threshold, as pteval and eval.tracks report them.
struct TrackingScores {
  ClearMot clear_mot;
  Idf1 idf1;
  Hota hota;
};
TrackingScores score_tracking(std::span<const Frame> frames, double threshold_m);

}  // namespace ptg::eval
