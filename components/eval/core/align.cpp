#include "components/eval/core/align.hpp"

#include <algorithm>
#include <map>

namespace ptg::eval {
namespace {

void by_stamp(std::vector<Sample>& s) {
  std::stable_sort(s.begin(), s.end(),
                   [](const Sample& a, const Sample& b) { return a.stamp_ns < b.stamp_ns; });
}

std::vector<Object> between(const Sample& a, const Sample& b, std::int64_t t) {
  const double span = static_cast<double>(b.stamp_ns - a.stamp_ns);
  const double w = span > 0 ? static_cast<double>(t - a.stamp_ns) / span : 0.0;
  std::map<std::uint32_t, const Object*> later;
  for (const auto& o : b.objects) later[o.id] = &o;
  std::vector<Object> out;
  for (const auto& o : a.objects) {
    const auto found = later.find(o.id);
    if (found != later.end()) {
      out.push_back({o.id, o.x + w * (found->second->x - o.x), o.y + w * (found->second->y - o.y)});
      later.erase(found);
    } else if (w <= 0.5) {
      out.push_back(o);
    }
  }
  if (w > 0.5) {
    for (const auto& [id, o] : later) out.push_back(*o);
  }
  return out;
}

}  // namespace

std::vector<Frame> align(std::vector<Sample> truth, std::vector<Sample> hypotheses,
                         std::int64_t max_gap_ns) {
  by_stamp(truth);
  by_stamp(hypotheses);
  std::vector<Frame> frames;
  auto next = truth.begin();  // the first truth sample after the hypothesis stamp
  for (auto& h : hypotheses) {
    const std::int64_t t = h.stamp_ns;
    while (next != truth.end() && next->stamp_ns <= t) ++next;
    const Sample* before = next == truth.begin() ? nullptr : &*(next - 1);
    const Sample* after = next == truth.end() ? nullptr : &*next;
    const bool near_before = before != nullptr && t - before->stamp_ns <= max_gap_ns;
    const bool near_after = after != nullptr && after->stamp_ns - t <= max_gap_ns;
    Frame f;
    f.stamp_ns = t;
    if (near_before && near_after) {
      f.truth = between(*before, *after, t);
    } else if (near_before) {
      f.truth = before->objects;
    } else if (near_after) {
      f.truth = after->objects;
    } else {
      continue;
    }
    f.hypotheses = std::move(h.objects);
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace ptg::eval
