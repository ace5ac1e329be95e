// Assignment of rows (tracks, truth objects) to columns (detections, hypotheses) under a gate.
// Plain C++: used by the tracker (tracker.people) and by pteval's matching (CLEAR MOT, IDF1,
// HOTA), so that both sides of a measurement pair objects the same way.
#pragma once

#include <cstddef>
#include <vector>

namespace ptg::util {

// A dense rows x cols matrix of costs, row-major. Entries above the gate are never paired.
struct CostMatrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> cost;  // rows * cols

  CostMatrix() = default;
  CostMatrix(std::size_t r, std::size_t c, double fill) : rows(r), cols(c), cost(r * c, fill) {}
  double& at(std::size_t r, std::size_t c) { return cost[r * cols + c]; }
  double at(std::size_t r, std::size_t c) const { return cost[r * cols + c]; }
};

inline constexpr int kUnassigned = -1;

// The column of each row, or kUnassigned. Pairs the most rows possible with cost <= gate and,
// among those pairings, the one of least total cost (what CLEAR MOT and a global-nearest-
// neighbour tracker want). Hungarian method with potentials, O(n^2 m) for n = min(rows, cols).
std::vector<int> hungarian(const CostMatrix& costs, double gate);

// Seed 003 section 2.4.3.1: pairs in ascending order of cost, each row and column used once,
// pairs above the gate skipped. O(n m log(n m)); not a global optimum.
std::vector<int> greedy(const CostMatrix& costs, double gate);

}  // namespace ptg::util
