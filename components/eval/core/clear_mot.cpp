// CLEAR MOT (Bernardin & Stiefelhagen 2008), with the bookkeeping of py-motmetrics for
// what the paper leaves open (fragmentations, mostly tracked / lost).
#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "components/eval/core/detail.hpp"
#include "components/eval/core/tracking_metrics.hpp"
#include "components/util/core/assignment.hpp"

namespace ptg::eval {
namespace {

// What a truth id carries from frame to frame.
struct TruthHistory {
  std::size_t present = 0;  // frames it appears in
  std::size_t tracked = 0;  // of which it was matched
  std::size_t fragmentations = 0;
  std::optional<std::uint32_t> last_match;      // hypothesis id of its latest match, ever
  std::optional<std::size_t> last_match_frame;  // index of the frame of that match
  bool lost_after_tracking = false;  // unmatched since a match: the next match is a fragment
};

// The hypothesis (index) of each truth object of one frame, or kUnassigned.
using FrameMatch = std::vector<int>;

// The paper's first step: a correspondence of the previous frame survives while its distance
// stays within the threshold, even if another hypothesis came closer (no needless switch).
void keep_previous(const Frame& frame, std::size_t frame_index, double threshold_m,
                   const std::map<std::uint32_t, TruthHistory>& history, FrameMatch& match,
                   std::vector<bool>& taken) {
  for (std::size_t t = 0; t < frame.truth.size(); ++t) {
    const auto it = history.find(frame.truth[t].id);
    if (it == history.end() || !it->second.last_match_frame) continue;
    if (*it->second.last_match_frame + 1 != frame_index) continue;
    for (std::size_t h = 0; h < frame.hypotheses.size(); ++h) {
      if (taken[h] || frame.hypotheses[h].id != *it->second.last_match) continue;
      if (detail::floor_distance(frame.truth[t], frame.hypotheses[h]) > threshold_m) break;
      match[t] = static_cast<int>(h);
      taken[h] = true;
      break;
    }
  }
}

// The second step: the most pairs within the threshold, of least total distance, among the
// objects the first step left free.
void match_remaining(const Frame& frame, double threshold_m, FrameMatch& match,
                     std::vector<bool>& taken) {
  std::vector<std::size_t> free_truth;
  std::vector<std::size_t> free_hypotheses;
  for (std::size_t t = 0; t < match.size(); ++t) {
    if (match[t] == util::kUnassigned) free_truth.push_back(t);
  }
  for (std::size_t h = 0; h < taken.size(); ++h) {
    if (!taken[h]) free_hypotheses.push_back(h);
  }
  util::CostMatrix costs(free_truth.size(), free_hypotheses.size(), 0.0);
  for (std::size_t r = 0; r < free_truth.size(); ++r) {
    for (std::size_t c = 0; c < free_hypotheses.size(); ++c) {
      costs.at(r, c) =
          detail::floor_distance(frame.truth[free_truth[r]], frame.hypotheses[free_hypotheses[c]]);
    }
  }
  const std::vector<int> pairs = util::hungarian(costs, threshold_m);
  for (std::size_t r = 0; r < pairs.size(); ++r) {
    if (pairs[r] == util::kUnassigned) continue;
    const std::size_t h = free_hypotheses[static_cast<std::size_t>(pairs[r])];
    match[free_truth[r]] = static_cast<int>(h);
    taken[h] = true;
  }
}

void count_matched(TruthHistory& truth, std::uint32_t hypothesis_id, std::size_t frame_index,
                   ClearMot& result) {
  ++result.matches;
  ++truth.tracked;
  if (truth.last_match && *truth.last_match != hypothesis_id) ++result.id_switches;
  if (truth.lost_after_tracking) ++truth.fragmentations;
  truth.lost_after_tracking = false;
  truth.last_match = hypothesis_id;
  truth.last_match_frame = frame_index;
}

void count_missed(TruthHistory& truth, ClearMot& result) {
  ++result.misses;
  if (truth.last_match) truth.lost_after_tracking = true;
}

std::size_t matched_count(const FrameMatch& match) {
  return static_cast<std::size_t>(
      std::count_if(match.begin(), match.end(), [](int h) { return h != util::kUnassigned; }));
}

void count_frame(const Frame& frame, std::size_t frame_index, const FrameMatch& match,
                 std::map<std::uint32_t, TruthHistory>& history, double& distance_sum,
                 ClearMot& result) {
  for (std::size_t t = 0; t < frame.truth.size(); ++t) {
    TruthHistory& truth = history[frame.truth[t].id];
    ++truth.present;
    if (match[t] == util::kUnassigned) {
      count_missed(truth, result);
      continue;
    }
    const Object& hypothesis = frame.hypotheses[static_cast<std::size_t>(match[t])];
    distance_sum += detail::floor_distance(frame.truth[t], hypothesis);
    count_matched(truth, hypothesis.id, frame_index, result);
  }
  result.false_positives += frame.hypotheses.size() - matched_count(match);
  result.truth_objects += frame.truth.size();
  result.hypothesis_objects += frame.hypotheses.size();
}

// Per truth id: mostly tracked, partially tracked or mostly lost, in exact integer arithmetic.
void classify_tracks(const std::map<std::uint32_t, TruthHistory>& history, ClearMot& result) {
  for (const auto& [id, truth] : history) {
    result.fragmentations += truth.fragmentations;
    if (truth.tracked * 5 >= truth.present * 4) {
      ++result.mostly_tracked;
    } else if (truth.tracked * 5 < truth.present) {
      ++result.mostly_lost;
    } else {
      ++result.partially_tracked;
    }
  }
  result.truth_ids = history.size();
}

}  // namespace

ClearMot score_clear_mot(std::span<const Frame> frames, double threshold_m) {
  detail::require_valid_threshold(threshold_m);
  ClearMot result;
  result.threshold_m = threshold_m;
  result.frames = frames.size();
  std::map<std::uint32_t, TruthHistory> history;
  std::set<std::uint32_t> hypothesis_ids;
  double distance_sum = 0.0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Frame& frame = frames[f];
    detail::require_unique_ids(frame);
    FrameMatch match(frame.truth.size(), util::kUnassigned);
    std::vector<bool> taken(frame.hypotheses.size(), false);
    keep_previous(frame, f, threshold_m, history, match, taken);
    match_remaining(frame, threshold_m, match, taken);
    count_frame(frame, f, match, history, distance_sum, result);
    for (const Object& h : frame.hypotheses) hypothesis_ids.insert(h.id);
  }
  classify_tracks(history, result);
  result.hypothesis_ids = hypothesis_ids.size();
  const std::size_t errors = result.misses + result.false_positives + result.id_switches;
  result.mota = 1.0 - detail::ratio(errors, result.truth_objects);
  result.motp_m = detail::ratio(distance_sum, static_cast<double>(result.matches));
  return result;
}

TrackingScores score_tracking(std::span<const Frame> frames, double threshold_m) {
  return {score_clear_mot(frames, threshold_m), score_idf1(frames, threshold_m),
          score_hota(frames, threshold_m)};
}

}  // namespace ptg::eval
