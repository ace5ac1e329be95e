#include "components/util/core/kd_tree.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace ptg::geometry {

namespace {

float squared_distance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x();
  const float dy = a.y() - b.y();
  const float dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

// The best k candidates so far, as keys (squared distance's bits << 32 | index): for
// non-negative floats the bit patterns order as the values do, so one integer array sorts both,
// and equal distances fall in index order (deterministic answers). Candidates are appended until
// the buffer holds 2k, then nth_element keeps the best k and tightens the bound. For SOR's k = 50
// this measured faster than a bounded binary heap (its sift branches mispredict) and than sorted
// insertion (1.2 - 1.5x).
struct KdTree::KnnCandidates {
  std::uint64_t* keys = nullptr;  // the caller's scratch buffer, not owned
  std::size_t k = 0;
  std::size_t capacity = 0;  // >= k + 1
  std::size_t count = 0;
  float bound = std::numeric_limits<float>::infinity();

  static std::uint64_t pack(float d2, std::uint32_t index) {
    return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(d2)) << 32) | index;
  }
  static float distance_of(std::uint64_t key) {
    return std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32));
  }

  float worst() const { return bound; }
  void push(std::uint32_t index, float d2) {
    keys[count++] = pack(d2, index);
    if (count == capacity) keep_best();
  }
  void keep_best() {
    std::nth_element(keys, keys + (k - 1), keys + count);
    count = k;
    bound = distance_of(keys[k - 1]);
  }
  // The best min(k, count), ascending when sorted.
  std::size_t finish(bool sorted) {
    if (count > k) keep_best();
    if (sorted) std::sort(keys, keys + count);
    return count;
  }
};

void KdTree::build(const std::vector<Eigen::Vector3f>& points) {
  if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("KdTree: more than 2^32 - 1 points");
  }
  points_.clear();
  original_.clear();
  nodes_.clear();
  skipped_ = 0;
  original_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) {
      original_.push_back(static_cast<std::uint32_t>(i));
    } else {
      ++skipped_;
    }
  }
  if (original_.empty()) return;
  // build_range reorders original_ (the permutation) while reading the caller's points through
  // it; points_ is filled from the final order afterwards.
  source_ = &points;
  nodes_.reserve(2 * (original_.size() / kLeafSize) + 1);
  build_range(0, static_cast<std::uint32_t>(original_.size()));
  source_ = nullptr;
  points_.resize(original_.size());
  for (std::size_t i = 0; i < original_.size(); ++i) points_[i] = points[original_[i]];
}

std::uint32_t KdTree::build_range(std::uint32_t begin, std::uint32_t end) {
  const auto self = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{0.0F, begin, end, 0, 0});
  if (end - begin <= kLeafSize) return self;
  const auto& src = *source_;
  Eigen::Vector3f lo = src[original_[begin]];
  Eigen::Vector3f hi = lo;
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(src[original_[i]]);
    hi = hi.cwiseMax(src[original_[i]]);
  }
  Eigen::Index axis = 0;
  const float extent = (hi - lo).maxCoeff(&axis);
  if (!(extent > 0.0F)) return self;  // all points identical: one leaf, however many
  const std::uint32_t mid = begin + (end - begin) / 2;
  const auto first = original_.begin();
  std::nth_element(first + begin, first + mid, first + end,
                   [&](std::uint32_t a, std::uint32_t b) { return src[a][axis] < src[b][axis]; });
  const float split = src[original_[mid]][axis];
  build_range(begin, mid);
  const std::uint32_t right = build_range(mid, end);
  Node& node = nodes_[self];  // re-read: the recursion may have moved the array
  node.split = split;
  node.axis = static_cast<std::uint32_t>(axis);
  node.right = right;
  return self;
}

// `offset` holds, per axis, how far the query lies outside the cell of `at` along that axis (0
// inside), and `cell_d2` their sum of squares: a lower bound on the squared distance of every
// point of the cell (incremental distance, Arya and Mount 1993). Tighter than the split plane
// alone, which is what keeps k = 50 queries cheap.
void KdTree::knn_visit(std::uint32_t at, const Eigen::Vector3f& q, KnnCandidates& heap,
                       float* offset, float cell_d2) const {
  const Node& node = nodes_[at];
  if (node.right == 0) {
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      const float d = squared_distance(points_[i], q);
      if (d < heap.worst()) heap.push(original_[i], d);
    }
    return;
  }
  const float diff = q[node.axis] - node.split;
  const std::uint32_t near = diff < 0.0F ? at + 1 : node.right;
  const std::uint32_t far = diff < 0.0F ? node.right : at + 1;
  knn_visit(near, q, heap, offset, cell_d2);
  const float old = offset[node.axis];
  const float far_d2 = cell_d2 - old * old + diff * diff;
  if (far_d2 < heap.worst()) {
    offset[node.axis] = diff;
    knn_visit(far, q, heap, offset, far_d2);
    offset[node.axis] = old;
  }
}

void KdTree::knn(const Eigen::Vector3f& query, std::size_t k,
                 std::vector<std::uint32_t>& out_indices, std::vector<float>& out_squared_distances,
                 bool sorted) const {
  const std::size_t n = std::min(k, points_.size());
  if (n == 0 || !query.allFinite()) {
    out_indices.clear();
    out_squared_distances.clear();
    return;
  }
  // Per-thread scratch for the candidates: grows to the largest k once, then never allocates;
  // queries from several threads on one tree stay independent.
  thread_local std::vector<std::uint64_t> scratch;
  const std::size_t capacity = 2 * n + 2;
  if (scratch.size() < capacity) scratch.resize(capacity);
  KnnCandidates heap{scratch.data(), n, capacity};
  float offset[3] = {0.0F, 0.0F, 0.0F};
  knn_visit(0, query, heap, offset, 0.0F);
  const std::size_t found = heap.finish(sorted);
  out_indices.resize(found);
  out_squared_distances.resize(found);
  for (std::size_t j = 0; j < found; ++j) {
    out_indices[j] = static_cast<std::uint32_t>(scratch[j]);
    out_squared_distances[j] = KnnCandidates::distance_of(scratch[j]);
  }
}

void KdTree::radius_visit(std::uint32_t at, const Eigen::Vector3f& q, float r2,
                          std::vector<std::uint32_t>& out, std::vector<float>* out_d2) const {
  const Node& node = nodes_[at];
  if (node.right == 0) {
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      const float d = squared_distance(points_[i], q);
      if (d <= r2) {
        out.push_back(original_[i]);
        if (out_d2 != nullptr) out_d2->push_back(d);
      }
    }
    return;
  }
  const float diff = q[node.axis] - node.split;
  const std::uint32_t near = diff < 0.0F ? at + 1 : node.right;
  const std::uint32_t far = diff < 0.0F ? node.right : at + 1;
  radius_visit(near, q, r2, out, out_d2);
  if (diff * diff <= r2) radius_visit(far, q, r2, out, out_d2);
}

void KdTree::radius(const Eigen::Vector3f& query, float r, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (points_.empty() || !query.allFinite() || !std::isfinite(r) || r < 0.0F) return;
  radius_visit(0, query, r * r, out, nullptr);
}

void KdTree::radius(const Eigen::Vector3f& query, float r, std::vector<std::uint32_t>& out_indices,
                    std::vector<float>& out_squared_distances) const {
  out_indices.clear();
  out_squared_distances.clear();
  if (points_.empty() || !query.allFinite() || !std::isfinite(r) || r < 0.0F) return;
  radius_visit(0, query, r * r, out_indices, &out_squared_distances);
}

bool KdTree::nearest(const Eigen::Vector3f& query, std::uint32_t& index,
                     float& squared_distance_out) const {
  if (points_.empty() || !query.allFinite()) return false;
  std::uint64_t keys[4];
  KnnCandidates heap{keys, 1, 4};
  float offset[3] = {0.0F, 0.0F, 0.0F};
  knn_visit(0, query, heap, offset, 0.0F);
  heap.finish(false);
  index = static_cast<std::uint32_t>(keys[0]);
  squared_distance_out = KnnCandidates::distance_of(keys[0]);
  return true;
}

std::size_t statistical_outlier_removal(std::vector<Eigen::Vector3f>& points, std::size_t k,
                                        double alpha, OutlierRemovalWorkspace& ws) {
  const std::size_t before = points.size();
  std::size_t finite = 0;
  for (const auto& p : points) finite += p.allFinite() ? 1 : 0;
  if (finite != before) {
    std::erase_if(points, [](const Eigen::Vector3f& p) { return !p.allFinite(); });
  }
  const std::size_t n = points.size();
  if (k == 0 || n < 3 || !std::isfinite(alpha)) return before - n;
  const std::size_t kk = std::min(k, n - 1);

  ws.tree.build(points);
  ws.mean_distance.resize(n);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    // k + 1: the nearest is the point itself (or a duplicate of it, at the same distance 0),
    // which adds nothing to the sum.
    // Unsorted: the sum does not care, and the point itself adds 0.
    ws.tree.knn(points[i], kk + 1, ws.indices, ws.squared_distances, false);
    double acc = 0.0;
    for (const float d2 : ws.squared_distances) acc += std::sqrt(static_cast<double>(d2));
    const double mean = acc / static_cast<double>(kk);
    ws.mean_distance[i] = static_cast<float>(mean);
    sum += mean;
    sum_sq += mean * mean;
  }
  const double mu = sum / static_cast<double>(n);
  const double variance = std::max(0.0, (sum_sq - sum * mu) / static_cast<double>(n - 1));
  const double limit = mu + alpha * std::sqrt(variance);

  ws.kept.clear();
  ws.kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (ws.mean_distance[i] <= limit) ws.kept.push_back(points[i]);
  }
  points.swap(ws.kept);
  return before - points.size();
}

}  // namespace ptg::geometry
