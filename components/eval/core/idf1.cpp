// IDF1 (Ristani et al. 2016): identities are matched once for the whole sequence, so a track
// that changes person half-way is penalised for every frame of the half it loses.
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "components/eval/core/detail.hpp"
#include "components/eval/core/tracking_metrics.hpp"
#include "components/util/core/assignment.hpp"

namespace ptg::eval {
namespace {

using IdPair = std::pair<std::uint32_t, std::uint32_t>;  // (truth id, hypothesis id)

// How often each id appears and how often each pair covers a frame together.
struct Occurrences {
  std::map<std::uint32_t, std::size_t> truth;
  std::map<std::uint32_t, std::size_t> hypotheses;
  std::map<IdPair, std::size_t> covered;  // frames both present and within the threshold
  std::size_t truth_total = 0;
  std::size_t hypothesis_total = 0;
};

Occurrences count_occurrences(std::span<const Frame> frames, double threshold_m) {
  Occurrences occ;
  for (const Frame& frame : frames) {
    detail::require_unique_ids(frame);
    for (const Object& t : frame.truth) ++occ.truth[t.id];
    for (const Object& h : frame.hypotheses) ++occ.hypotheses[h.id];
    for (const Object& t : frame.truth) {
      for (const Object& h : frame.hypotheses) {
        if (detail::floor_distance(t, h) <= threshold_m) ++occ.covered[{t.id, h.id}];
      }
    }
    occ.truth_total += frame.truth.size();
    occ.hypothesis_total += frame.hypotheses.size();
  }
  return occ;
}

// The ids that cover something together; an id that never does stays unmatched whatever the
// matching, so leaving it out of the matrix changes nothing and keeps the matrix small.
struct Candidates {
  std::vector<std::uint32_t> truth;
  std::vector<std::uint32_t> hypotheses;
};

Candidates candidates(const Occurrences& occ) {
  std::set<std::uint32_t> truth;
  std::set<std::uint32_t> hypotheses;
  for (const auto& entry : occ.covered) {
    truth.insert(entry.first.first);
    hypotheses.insert(entry.first.second);
  }
  return {{truth.begin(), truth.end()}, {hypotheses.begin(), hypotheses.end()}};
}

// (T + H) x (H + T): truth rows then one "unmatched" row per hypothesis; hypothesis columns then
// one "unmatched" column per truth id. A real pair costs its IDFN + IDFP, leaving an id
// unmatched costs all its detections, and two dummies pair for free; forbidden entries are
// infinite, so hungarian (which maximises the pairs) always finds a perfect matching.
util::CostMatrix identity_costs(const Occurrences& occ, const Candidates& c) {
  const std::size_t nt = c.truth.size();
  const std::size_t nh = c.hypotheses.size();
  util::CostMatrix costs(nt + nh, nh + nt, std::numeric_limits<double>::infinity());
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t truth_n = occ.truth.at(c.truth[t]);
    for (std::size_t h = 0; h < nh; ++h) {
      const auto it = occ.covered.find({c.truth[t], c.hypotheses[h]});
      if (it == occ.covered.end()) continue;
      const std::size_t hypothesis_n = occ.hypotheses.at(c.hypotheses[h]);
      costs.at(t, h) = static_cast<double>(truth_n + hypothesis_n - 2 * it->second);
    }
    costs.at(t, nh + t) = static_cast<double>(truth_n);
  }
  for (std::size_t h = 0; h < nh; ++h) {
    costs.at(nt + h, h) = static_cast<double>(occ.hypotheses.at(c.hypotheses[h]));
    for (std::size_t t = 0; t < nt; ++t) costs.at(nt + h, nh + t) = 0.0;
  }
  return costs;
}

std::vector<IdentityMatch> match_identities(const Occurrences& occ) {
  const Candidates c = candidates(occ);
  const std::vector<int> assigned =
      util::hungarian(identity_costs(occ, c), std::numeric_limits<double>::max());
  std::vector<IdentityMatch> matches;
  for (std::size_t t = 0; t < c.truth.size(); ++t) {
    if (assigned[t] == util::kUnassigned) continue;
    const auto h = static_cast<std::size_t>(assigned[t]);
    if (h >= c.hypotheses.size()) continue;  // its "unmatched" column
    const std::size_t frames = occ.covered.at({c.truth[t], c.hypotheses[h]});
    matches.push_back({c.truth[t], c.hypotheses[h], frames});
  }
  return matches;
}

}  // namespace

Idf1 score_idf1(std::span<const Frame> frames, double threshold_m) {
  detail::require_valid_threshold(threshold_m);
  const Occurrences occ = count_occurrences(frames, threshold_m);
  Idf1 result;
  result.threshold_m = threshold_m;
  result.matches = match_identities(occ);
  for (const IdentityMatch& m : result.matches) result.idtp += m.frames;
  result.idfn = occ.truth_total - result.idtp;
  result.idfp = occ.hypothesis_total - result.idtp;
  result.idp = detail::ratio(result.idtp, result.idtp + result.idfp);
  result.idr = detail::ratio(result.idtp, result.idtp + result.idfn);
  result.idf1 = detail::ratio(2 * result.idtp, 2 * result.idtp + result.idfp + result.idfn);
  return result;
}

}  // namespace ptg::eval
