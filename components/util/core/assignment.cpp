#include "components/util/core/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace ptg::util {
namespace {

// Minimum-cost assignment of every row of an n x m matrix (n <= m) to a distinct column, by
// successive shortest augmenting paths with row and column potentials (Kuhn-Munkres). `a` is
// 1-based inside the loop to keep a virtual column 0 as the path's root.
std::vector<int> solve_rows_into_columns(std::size_t n, std::size_t m,
                                         const std::vector<double>& a) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0);
  std::vector<double> v(m + 1, 0.0);
  std::vector<std::size_t> row_of_col(m + 1, 0);  // 0: free
  std::vector<std::size_t> way(m + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    row_of_col[0] = i;
    std::size_t col = 0;
    std::vector<double> min_to(m + 1, inf);
    std::vector<bool> used(m + 1, false);
    do {
      used[col] = true;
      const std::size_t row = row_of_col[col];
      double delta = inf;
      std::size_t next = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = a[(row - 1) * m + (j - 1)] - u[row] - v[j];
        if (reduced < min_to[j]) {
          min_to[j] = reduced;
          way[j] = col;
        }
        if (min_to[j] < delta) {
          delta = min_to[j];
          next = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of_col[j]] += delta;
          v[j] -= delta;
        } else {
          min_to[j] -= delta;
        }
      }
      col = next;
    } while (row_of_col[col] != 0);
    do {
      const std::size_t previous = way[col];
      row_of_col[col] = row_of_col[previous];
      col = previous;
    } while (col != 0);
  }
  std::vector<int> col_of_row(n, kUnassigned);
  for (std::size_t j = 1; j <= m; ++j) {
    if (row_of_col[j] != 0) col_of_row[row_of_col[j] - 1] = static_cast<int>(j - 1);
  }
  return col_of_row;
}

bool allowed(double c, double gate) {
  return std::isfinite(c) && c <= gate;
}

}  // namespace

std::vector<int> hungarian(const CostMatrix& costs, double gate) {
  std::vector<int> result(costs.rows, kUnassigned);
  if (costs.rows == 0 || costs.cols == 0) return result;
  // A forbidden pair costs more than every allowed pairing together, so the optimum first
  // minimises the number of forbidden pairs (maximises the allowed ones), then the total cost.
  double worst = 0.0;
  for (const double c : costs.cost) {
    if (allowed(c, gate)) worst = std::max(worst, std::abs(c));
  }
  const std::size_t pairs = std::min(costs.rows, costs.cols);
  const double forbidden = (worst + 1.0) * static_cast<double>(pairs + 1) * 2.0;
  const bool transpose = costs.rows > costs.cols;
  const std::size_t n = transpose ? costs.cols : costs.rows;
  const std::size_t m = transpose ? costs.rows : costs.cols;
  std::vector<double> a(n * m);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      const double c = transpose ? costs.at(j, i) : costs.at(i, j);
      a[i * m + j] = allowed(c, gate) ? c : forbidden;
    }
  }
  const auto solved = solve_rows_into_columns(n, m, a);
  for (std::size_t i = 0; i < n; ++i) {
    if (solved[i] == kUnassigned) continue;
    const auto j = static_cast<std::size_t>(solved[i]);
    const std::size_t row = transpose ? j : i;
    const std::size_t col = transpose ? i : j;
    if (allowed(costs.at(row, col), gate)) result[row] = static_cast<int>(col);
  }
  return result;
}

std::vector<int> greedy(const CostMatrix& costs, double gate) {
  std::vector<int> result(costs.rows, kUnassigned);
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < costs.cost.size(); ++k) {
    if (allowed(costs.cost[k], gate)) order.push_back(k);
  }
  // Ties by index, so the outcome does not depend on the sort's implementation.
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return std::pair(costs.cost[x], x) < std::pair(costs.cost[y], y);
  });
  std::vector<bool> col_used(costs.cols, false);
  for (const std::size_t k : order) {
    const std::size_t r = k / costs.cols;
    const std::size_t c = k % costs.cols;
    if (result[r] != kUnassigned || col_used[c]) continue;
    result[r] = static_cast<int>(c);
    col_used[c] = true;
  }
  return result;
}

}  // namespace ptg::util
