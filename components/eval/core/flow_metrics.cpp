#include "components/eval/core/flow_metrics.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/eval/core/detail.hpp"
#include "components/util/core/assignment.hpp"

namespace ptg::eval {
namespace {

struct Stamp {
  std::int64_t ns = 0;
  bool truth = false;
};

// |a - b| without signed overflow: unsigned arithmetic wraps, and the true difference fits.
std::uint64_t abs_diff(std::int64_t a, std::int64_t b) {
  const auto ua = static_cast<std::uint64_t>(a);
  const auto ub = static_cast<std::uint64_t>(b);
  return a > b ? ua - ub : ub - ua;
}

std::vector<Stamp> merged_stamps(std::span<const FlowEvent> truth,
                                 std::span<const FlowEvent> detected, FlowDirection direction) {
  std::vector<Stamp> stamps;
  for (const FlowEvent& e : truth) {
    if (e.direction == direction) stamps.push_back({e.stamp_ns, true});
  }
  for (const FlowEvent& e : detected) {
    if (e.direction == direction) stamps.push_back({e.stamp_ns, false});
  }
  std::sort(stamps.begin(), stamps.end(),
            [](const Stamp& a, const Stamp& b) { return a.ns < b.ns; });
  return stamps;
}

// The optimal number of pairs among events close enough in time to interact.
std::size_t match_window(std::span<const Stamp> window, std::int64_t tolerance_ns) {
  std::vector<std::int64_t> truth;
  std::vector<std::int64_t> detected;
  for (const Stamp& s : window) (s.truth ? truth : detected).push_back(s.ns);
  util::CostMatrix costs(truth.size(), detected.size(), 0.0);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (std::size_t d = 0; d < detected.size(); ++d) {
      costs.at(t, d) = static_cast<double>(abs_diff(truth[t], detected[d]));
    }
  }
  const std::vector<int> pairs = util::hungarian(costs, static_cast<double>(tolerance_ns));
  return static_cast<std::size_t>(
      std::count_if(pairs.begin(), pairs.end(), [](int d) { return d != util::kUnassigned; }));
}

// A gap longer than the tolerance between consecutive stamps separates events that can never
// pair, so a day of events becomes many small matchings instead of one large one.
std::size_t count_pairs(const std::vector<Stamp>& stamps, std::int64_t tolerance_ns) {
  const auto tolerance = static_cast<std::uint64_t>(tolerance_ns);
  const std::span<const Stamp> all(stamps);
  std::size_t pairs = 0;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= all.size(); ++i) {
    if (i < all.size() && abs_diff(all[i].ns, all[i - 1].ns) <= tolerance) continue;
    pairs += match_window(all.subspan(begin, i - begin), tolerance_ns);
    begin = i;
  }
  return pairs;
}

FlowScores make_scores(std::size_t tp, std::size_t fn, std::size_t fp) {
  FlowScores s;
  s.tp = tp;
  s.fn = fn;
  s.fp = fp;
  s.precision = detail::ratio(tp, tp + fp);
  s.recall = detail::ratio(tp, tp + fn);
  s.accuracy = detail::ratio(tp, tp + fn + fp);
  return s;
}

FlowScores score_direction(std::span<const FlowEvent> truth, std::span<const FlowEvent> detected,
                           FlowDirection direction, std::int64_t tolerance_ns) {
  const std::vector<Stamp> stamps = merged_stamps(truth, detected, direction);
  const auto truth_n = static_cast<std::size_t>(
      std::count_if(stamps.begin(), stamps.end(), [](const Stamp& s) { return s.truth; }));
  const std::size_t tp = count_pairs(stamps, tolerance_ns);
  return make_scores(tp, truth_n - tp, stamps.size() - truth_n - tp);
}

}  // namespace

FlowMetrics score_flow(std::span<const FlowEvent> truth, std::span<const FlowEvent> detected,
                       std::int64_t tolerance_ns) {
  if (tolerance_ns < 0) {
    throw std::invalid_argument("pteval: the flow time tolerance must be >= 0 ns, got " +
                                std::to_string(tolerance_ns));
  }
  FlowMetrics m;
  m.tolerance_ns = tolerance_ns;
  m.a_to_b = score_direction(truth, detected, FlowDirection::kAToB, tolerance_ns);
  m.b_to_a = score_direction(truth, detected, FlowDirection::kBToA, tolerance_ns);
  m.both =
      make_scores(m.a_to_b.tp + m.b_to_a.tp, m.a_to_b.fn + m.b_to_a.fn, m.a_to_b.fp + m.b_to_a.fp);
  return m;
}

}  // namespace ptg::eval
