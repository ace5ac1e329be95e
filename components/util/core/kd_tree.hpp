// A static 3-D k-d tree over a point cloud: built once, queried many times (k nearest neighbours,
// fixed-radius neighbours, nearest). Used by the statistical outlier removal of the per-user
// clouds (seed 001 section 2.6.4, k = 50) and, later, by the ToF propagator's correspondences
// (~2000-point clouds against 19200-pixel frames). Plain C++ and Eigen.
//
// Layout: the finite points are copied, reordered so that every leaf's points are contiguous,
// into one flat array; the nodes live in a second flat array in pre-order (a node's left child is
// the next node), so there is no per-node heap allocation and a query touches memory in order.
// Queries allocate nothing once the caller's output vectors have grown to the largest answer.
// Indices in answers refer to the vector given to build(): non-finite points are not inserted, so
// their indices never appear, and everything else keeps its place in the caller's numbering.
//
// Also here: statistical outlier removal (Rusu et al. 2008, reference [25] of seed 001), which
// is the tree's first user and is wanted by more than one component.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptg::geometry {

class KdTree {
 public:
  // Points per leaf: small enough that a leaf is a few cache lines, large enough that the tree
  // is shallow (about log2(n / 10) levels).
  static constexpr std::uint32_t kLeafSize = 10;

  KdTree() = default;
  explicit KdTree(const std::vector<Eigen::Vector3f>& points) { build(points); }

  // (Re)builds over `points`, reusing this tree's storage. O(n log n). Throws
  // std::invalid_argument with more than 2^32 - 1 points (indices are 32-bit).
  void build(const std::vector<Eigen::Vector3f>& points);

  std::size_t size() const { return points_.size(); }  // finite points inserted
  bool empty() const { return points_.empty(); }
  std::size_t skipped() const { return skipped_; }  // non-finite points left out by build()

  // The min(k, size()) nearest points to `query`, nearest first: their indices in the vector
  // given to build() and their squared distances (m^2 for points in metres). Among points at
  // exactly the same distance the order is unspecified. Empty for an empty tree, k = 0 or a
  // non-finite query. The outputs are resized, never shrunk in capacity. sorted = false leaves
  // the same set in no particular order, for callers that only sum or count (a little faster).
  void knn(const Eigen::Vector3f& query, std::size_t k, std::vector<std::uint32_t>& out_indices,
           std::vector<float>& out_squared_distances, bool sorted = true) const;

  // Every point within `r` of `query` (distance <= r), in no particular order. Empty for r < 0,
  // a non-finite query or r. The second form also returns the squared distances, in step.
  void radius(const Eigen::Vector3f& query, float r, std::vector<std::uint32_t>& out) const;
  void radius(const Eigen::Vector3f& query, float r, std::vector<std::uint32_t>& out_indices,
              std::vector<float>& out_squared_distances) const;

  // The nearest point: false (outputs untouched) for an empty tree or a non-finite query.
  bool nearest(const Eigen::Vector3f& query, std::uint32_t& index, float& squared_distance) const;

 private:
  // right == 0 marks a leaf holding points [begin, end) (the root is node 0 and nobody's right
  // child, so 0 is free). Inner nodes: points [begin, mid) have coordinate `axis` <= split,
  // points [mid, end) >= split; the left child is the next node, the right one is `right`.
  struct Node {
    float split = 0.0F;
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
    std::uint32_t right = 0;
    std::uint32_t axis = 0;
  };

  std::uint32_t build_range(std::uint32_t begin, std::uint32_t end);
  struct KnnCandidates;
  void knn_visit(std::uint32_t node, const Eigen::Vector3f& q, KnnCandidates& heap, float* offset,
                 float cell_d2) const;
  void radius_visit(std::uint32_t node, const Eigen::Vector3f& q, float r2,
                    std::vector<std::uint32_t>& out, std::vector<float>* out_d2) const;

  std::vector<Eigen::Vector3f> points_;  // finite points, in leaf order
  std::vector<std::uint32_t> original_;  // points_[i] is input point original_[i]
  std::vector<Node> nodes_;
  std::size_t skipped_ = 0;
  const std::vector<Eigen::Vector3f>* source_ = nullptr;  // the input, during build() only
};

// Scratch space for statistical_outlier_removal, kept by the caller between calls so that a
// steady stream of clouds of similar size allocates nothing.
struct OutlierRemovalWorkspace {
  KdTree tree;
  std::vector<std::uint32_t> indices;
  std::vector<float> squared_distances;
  std::vector<float> mean_distance;
  std::vector<Eigen::Vector3f> kept;
};

// Statistical outlier removal as in Rusu et al. 2008 (PCL's StatisticalOutlierRemoval), the
// method seed 001 section 2.6.4 cites: for every point the mean distance d_i to its k nearest
// neighbours (not counting itself); over the cloud the mean mu and the standard deviation sigma
// (sample, n - 1) of the d_i; points with d_i <= mu + alpha * sigma are kept, in their order.
// The seed's sentence about it is garbled by the PDF extraction; this is the cited method.
// With fewer than k + 1 points, k becomes size - 1; clouds of fewer than 3 points, k = 0 or a
// non-finite alpha are left as they are (apart from non-finite points, which are always removed).
// Returns the number of points removed (non-finite ones included).
std::size_t statistical_outlier_removal(std::vector<Eigen::Vector3f>& points, std::size_t k,
                                        double alpha, OutlierRemovalWorkspace& workspace);

}  // namespace ptg::geometry
