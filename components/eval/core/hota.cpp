// HOTA (Luiten et al. 2021) for points on the floor: detection and association accuracy at 19
// localisation thresholds alpha, combined as sqrt(DetA * AssA) and averaged.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "components/eval/core/detail.hpp"
#include "components/eval/core/tracking_metrics.hpp"
#include "components/util/core/assignment.hpp"

namespace ptg::eval {
namespace {

constexpr std::size_t kAlphas = 19;
// A similarity computed through a square root may land a hair below an alpha it equals.
constexpr double kAlphaTolerance = 1e-12;
// The paper's epsilon: similarity only breaks ties of the association score.
constexpr double kSimilarityWeight = 1e-6;

// Exact 0.05, 0.10, ..., 0.95 (k / 20 rounds once; 0.05 * k would accumulate error).
double alpha_at(std::size_t k) {
  return static_cast<double>(k + 1) / 20.0;
}
bool reaches(double similarity, std::size_t k) {
  return similarity >= alpha_at(k) - kAlphaTolerance;
}

using IdPair = std::pair<std::uint32_t, std::uint32_t>;  // (truth id, hypothesis id)
using PerAlpha = std::array<std::size_t, kAlphas>;

// First pass: detections per id, and per pair the frames where it could match at each alpha.
struct Potential {
  std::map<std::uint32_t, std::size_t> truth;
  std::map<std::uint32_t, std::size_t> hypotheses;
  std::map<IdPair, PerAlpha> pairs;
  std::size_t truth_total = 0;
  std::size_t hypothesis_total = 0;
};

// truth x hypotheses similarities max(0, 1 - d / threshold).
util::CostMatrix similarities(const Frame& frame, double threshold_m) {
  util::CostMatrix s = detail::distance_matrix(frame.truth, frame.hypotheses);
  for (double& value : s.cost) value = std::max(0.0, 1.0 - value / threshold_m);
  return s;
}

Potential count_potential(std::span<const Frame> frames, double threshold_m) {
  Potential p;
  for (const Frame& frame : frames) {
    detail::require_unique_ids(frame);
    for (const Object& t : frame.truth) ++p.truth[t.id];
    for (const Object& h : frame.hypotheses) ++p.hypotheses[h.id];
    const util::CostMatrix s = similarities(frame, threshold_m);
    for (std::size_t t = 0; t < s.rows; ++t) {
      for (std::size_t h = 0; h < s.cols; ++h) {
        if (s.at(t, h) <= 0.0) continue;
        PerAlpha& counts = p.pairs[{frame.truth[t].id, frame.hypotheses[h].id}];
        for (std::size_t k = 0; k < kAlphas; ++k) counts[k] += reaches(s.at(t, h), k) ? 1 : 0;
      }
    }
    p.truth_total += frame.truth.size();
    p.hypothesis_total += frame.hypotheses.size();
  }
  return p;
}

// TPA / (TPA + FNA + FPA) of a pair that shares `together` matches: FNA and FPA are the other
// detections of the truth and of the hypothesis.
double association(std::size_t together, std::size_t truth_n, std::size_t hypothesis_n) {
  return detail::ratio(together, truth_n + hypothesis_n - together);
}

// Second pass, one per alpha.
struct AlphaTally {
  std::size_t tp = 0;
  double similarity_sum = 0.0;
  std::map<IdPair, std::size_t> matched;
};

// Pairs allowed at alpha cost 1 - A_max (the association score the pair would have if it
// matched wherever it could) plus a tiny share of 1 - S; hungarian takes the most pairs first.
void match_frame(const Frame& frame, const util::CostMatrix& s, const Potential& p, std::size_t k,
                 AlphaTally& tally) {
  util::CostMatrix costs(s.rows, s.cols, std::numeric_limits<double>::infinity());
  for (std::size_t t = 0; t < s.rows; ++t) {
    for (std::size_t h = 0; h < s.cols; ++h) {
      if (!reaches(s.at(t, h), k)) continue;
      const std::uint32_t truth_id = frame.truth[t].id;
      const std::uint32_t hypothesis_id = frame.hypotheses[h].id;
      const double a_max = association(p.pairs.at({truth_id, hypothesis_id})[k],
                                       p.truth.at(truth_id), p.hypotheses.at(hypothesis_id));
      costs.at(t, h) = (1.0 - a_max) + kSimilarityWeight * (1.0 - s.at(t, h));
    }
  }
  const std::vector<int> pairs = util::hungarian(costs, std::numeric_limits<double>::max());
  for (std::size_t t = 0; t < pairs.size(); ++t) {
    if (pairs[t] == util::kUnassigned) continue;
    const auto h = static_cast<std::size_t>(pairs[t]);
    ++tally.tp;
    tally.similarity_sum += s.at(t, h);
    ++tally.matched[{frame.truth[t].id, frame.hypotheses[h].id}];
  }
}

HotaAtAlpha finish_alpha(std::size_t k, const AlphaTally& tally, const Potential& p) {
  HotaAtAlpha a;
  a.alpha = alpha_at(k);
  a.tp = tally.tp;
  a.fn = p.truth_total - tally.tp;
  a.fp = p.hypothesis_total - tally.tp;
  a.det_a = detail::ratio(a.tp, a.tp + a.fn + a.fp);
  double weighted = 0.0;  // sum over the TPs of their pair's association score
  for (const auto& [pair, together] : tally.matched) {
    const double score =
        association(together, p.truth.at(pair.first), p.hypotheses.at(pair.second));
    weighted += static_cast<double>(together) * score;
  }
  a.ass_a = a.tp > 0 ? weighted / static_cast<double>(a.tp) : (std::isnan(a.det_a) ? a.det_a : 0.0);
  a.loc_a = detail::ratio(tally.similarity_sum, static_cast<double>(a.tp));
  a.hota = std::sqrt(a.det_a * a.ass_a);
  return a;
}

// Means over the alphas; LocA only over those with a TP, since it is undefined without one.
void average_alphas(Hota& result) {
  double loc_sum = 0.0;
  std::size_t loc_n = 0;
  for (const HotaAtAlpha& a : result.per_alpha) {
    result.hota += a.hota / static_cast<double>(kAlphas);
    result.det_a += a.det_a / static_cast<double>(kAlphas);
    result.ass_a += a.ass_a / static_cast<double>(kAlphas);
    if (std::isnan(a.loc_a)) continue;
    loc_sum += a.loc_a;
    ++loc_n;
  }
  result.loc_a = detail::ratio(loc_sum, static_cast<double>(loc_n));
}

}  // namespace

Hota score_hota(std::span<const Frame> frames, double threshold_m) {
  detail::require_valid_threshold(threshold_m);
  const Potential p = count_potential(frames, threshold_m);
  std::array<AlphaTally, kAlphas> tallies;
  for (const Frame& frame : frames) {
    const util::CostMatrix s = similarities(frame, threshold_m);
    for (std::size_t k = 0; k < kAlphas; ++k) match_frame(frame, s, p, k, tallies[k]);
  }
  Hota result;
  result.threshold_m = threshold_m;
  for (std::size_t k = 0; k < kAlphas; ++k)
    result.per_alpha.push_back(finish_alpha(k, tallies[k], p));
  average_alphas(result);
  return result;
}

}  // namespace ptg::eval
