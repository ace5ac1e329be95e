#include "graph/runtime/transform_buffer.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace ptg::runtime {

namespace {
std::string seconds(std::int64_t ns) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f s", static_cast<double>(ns) * 1e-9);
  return buf;
}
}  // namespace

TransformBuffer::TransformBuffer(std::int64_t window_ns, std::int64_t tolerance_ns)
    : window_ns_(window_ns), tolerance_ns_(tolerance_ns) {}

TransformBuffer::Edge& TransformBuffer::edge_for(const std::string& parent,
                                                 const std::string& child) {
  if (parent == child)
    throw std::invalid_argument("frame '" + child + "' cannot be its own parent");
  auto [it, inserted] = edges_.try_emplace(child);
  if (!inserted && it->second.parent != parent) {
    throw std::invalid_argument("frame '" + child + "' already has parent '" + it->second.parent +
                                "', cannot also have '" + parent + "'");
  }
  it->second.parent = parent;
  return it->second;
}

void TransformBuffer::set_static(const std::string& parent, const std::string& child,
                                 const Eigen::Isometry3d& parent_T_child) {
  std::lock_guard lock(mutex_);
  auto& e = edge_for(parent, child);
  e.is_static = true;
  e.fixed = parent_T_child;
  e.samples.clear();
}

void TransformBuffer::add(const std::string& parent, const std::string& child,
                          std::int64_t stamp_ns, const Eigen::Isometry3d& parent_T_child) {
  std::lock_guard lock(mutex_);
  auto& e = edge_for(parent, child);
  e.is_static = false;
  if (!e.samples.empty() && stamp_ns < e.samples.back().stamp_ns - window_ns_) {
    ++ignored_;
    return;
  }
  const Sample s{stamp_ns, Eigen::Quaterniond(parent_T_child.rotation()).normalized(),
                 parent_T_child.translation()};
  const auto at = std::upper_bound(e.samples.begin(), e.samples.end(), stamp_ns,
                                   [](std::int64_t t, const Sample& x) { return t < x.stamp_ns; });
  e.samples.insert(at, s);
  while (e.samples.front().stamp_ns < e.samples.back().stamp_ns - window_ns_) e.samples.pop_front();
}

TransformResult TransformBuffer::edge_at(const std::string& child, const Edge& e,
                                         std::int64_t stamp_ns) const {
  if (e.is_static) return e.fixed;
  const auto& s = e.samples;
  const std::string window = "buffered " + e.parent + " -> " + child + " covers " +
                             seconds(s.front().stamp_ns) + " .. " + seconds(s.back().stamp_ns);
  if (stamp_ns == component::kLatestTransform) {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = s.back().rotation.toRotationMatrix();
    out.translation() = s.back().translation;
    return out;
  }
  if (stamp_ns < s.front().stamp_ns) {
    return TransformError{"stamp " + seconds(stamp_ns) + " is older than the transforms kept (" +
                          window + ")"};
  }
  if (stamp_ns > s.back().stamp_ns + tolerance_ns_) {
    return TransformError{"stamp " + seconds(stamp_ns) + " is newer than the latest transform (" +
                          window + ", tolerance " + seconds(tolerance_ns_) + ")"};
  }
  auto after = std::lower_bound(s.begin(), s.end(), stamp_ns,
                                [](const Sample& x, std::int64_t t) { return x.stamp_ns < t; });
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (after == s.end()) {  // within tolerance past the newest: hold it
    out.linear() = s.back().rotation.toRotationMatrix();
    out.translation() = s.back().translation;
    return out;
  }
  if (after->stamp_ns == stamp_ns || after == s.begin()) {
    out.linear() = after->rotation.toRotationMatrix();
    out.translation() = after->translation;
    return out;
  }
  const auto before = std::prev(after);
  const double t = static_cast<double>(stamp_ns - before->stamp_ns) /
                   static_cast<double>(after->stamp_ns - before->stamp_ns);
  out.linear() = before->rotation.slerp(t, after->rotation).toRotationMatrix();
  out.translation() = (1 - t) * before->translation + t * after->translation;
  return out;
}

std::optional<std::vector<std::string>> TransformBuffer::chain_up(const std::string& frame) const {
  std::vector<std::string> chain{frame};
  for (std::size_t guard = 0; guard <= edges_.size(); ++guard) {
    const auto it = edges_.find(chain.back());
    if (it == edges_.end()) return chain;  // the last is a root
    chain.push_back(it->second.parent);
  }
  return std::nullopt;
}

TransformResult TransformBuffer::to_root(const std::string& frame, std::int64_t stamp_ns,
                                         std::vector<std::string>& chain) const {
  auto up = chain_up(frame);
  if (!up) return TransformError{"frames above '" + frame + "' form a loop"};
  chain = std::move(*up);
  Eigen::Isometry3d root_T_frame = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    auto step = edge_at(chain[i], edges_.at(chain[i]), stamp_ns);
    if (auto* err = std::get_if<TransformError>(&step)) return *err;
    root_T_frame = std::get<Eigen::Isometry3d>(step) * root_T_frame;
  }
  return root_T_frame;
}

TransformResult TransformBuffer::lookup(const std::string& target, const std::string& source,
                                        std::int64_t stamp_ns) const {
  std::lock_guard lock(mutex_);
  std::set<std::string> known;
  for (const auto& [child, e] : edges_) {
    known.insert(child);
    known.insert(e.parent);
  }
  for (const auto* f : {&target, &source}) {
    if (!known.contains(*f)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      return TransformError{"unknown frame '" + *f + "' (known: " + (list.empty() ? "none" : list) +
                            ")"};
    }
  }
  std::vector<std::string> source_chain;
  std::vector<std::string> target_chain;
  auto root_T_source = to_root(source, stamp_ns, source_chain);
  if (auto* err = std::get_if<TransformError>(&root_T_source)) return *err;
  auto root_T_target = to_root(target, stamp_ns, target_chain);
  if (auto* err = std::get_if<TransformError>(&root_T_target)) return *err;
  if (source_chain.back() != target_chain.back()) {
    return TransformError{"frames '" + source + "' (tree of '" + source_chain.back() + "') and '" +
                          target + "' (tree of '" + target_chain.back() + "') are not connected"};
  }
  return Eigen::Isometry3d(std::get<Eigen::Isometry3d>(root_T_target).inverse() *
                           std::get<Eigen::Isometry3d>(root_T_source));
}

std::vector<std::string> TransformBuffer::frames() const {
  std::lock_guard lock(mutex_);
  std::set<std::string> known;
  for (const auto& [child, e] : edges_) {
    known.insert(child);
    known.insert(e.parent);
  }
  return {known.begin(), known.end()};
}

std::uint64_t TransformBuffer::ignored_samples() const {
  std::lock_guard lock(mutex_);
  return ignored_;
}

std::optional<std::int64_t> TransformBuffer::newest_stamp(const std::string& target,
                                                          const std::string& source) const {
  std::lock_guard lock(mutex_);
  const auto up_source = chain_up(source);
  const auto up_target = chain_up(target);
  if (!up_source || !up_target || up_source->back() != up_target->back()) return std::nullopt;
  // The edges of the two chains above their meeting point cancel out of the lookup; below it,
  // the oldest of the dynamic edges' newest samples bounds what interpolates.
  const auto newest = [&](const std::vector<std::string>& mine,
                          const std::vector<std::string>& other) {
    std::int64_t out = component::kLatestTransform;
    for (std::size_t i = 0; i + 1 < mine.size(); ++i) {
      if (std::find(other.begin(), other.end(), mine[i]) != other.end()) break;
      const Edge& e = edges_.at(mine[i]);
      if (!e.is_static && !e.samples.empty()) out = std::min(out, e.samples.back().stamp_ns);
    }
    return out;
  };
  return std::min(newest(*up_source, *up_target), newest(*up_target, *up_source));
}

}  // namespace ptg::runtime
