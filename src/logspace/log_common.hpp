#pragma once
// Shared pieces of the log-space solvers: a padded copy of the problem (one ring of obstacle
// cells around the map, so neighbour access needs no bounds checks) and report helpers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hbvp/solver.hpp"

namespace hbvp::detail {

inline constexpr double kNegInf = -std::numeric_limits<double>::infinity();

/// The problem on a (w+2) x (h+2) grid whose border ring is obstacle.
/// Neighbour k of padded index i is i + offset[k]; k = 0 left, 1 right, 2 up, 3 down.
struct PaddedProblem {
  int width = 0;   // padded
  int height = 0;  // padded
  std::vector<Node> nodes;
  std::vector<double> weight[4];  // stencil weight towards neighbour k (free cells only)
  std::ptrdiff_t offset[4] = {};

  PaddedProblem() = default;
  explicit PaddedProblem(const Problem& problem) { assign(problem); }
  /// Rebuilds for `problem` in the buffers already held (a Solver's kept workspace).
  void assign(const Problem& problem);
  std::size_t size() const { return nodes.size(); }
  std::size_t index(int x, int y) const {  // (x, y) in map coordinates
    return static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x + 1);
  }
};

/// Eq. (2) for l = ln q at free cell i: the log-sum-exp of its neighbours' l + ln a, which
/// never under- or overflows however small q is; -inf where every neighbour is -inf.
inline double logRelaxed(const PaddedProblem& pp, const std::vector<double>& l, std::size_t i) {
  const double n0 = l[i + pp.offset[0]], n1 = l[i + pp.offset[1]], n2 = l[i + pp.offset[2]],
               n3 = l[i + pp.offset[3]];
  const double m = std::max(std::max(n0, n1), std::max(n2, n3));
  if (m == kNegInf) return kNegInf;
  const double s = pp.weight[0][i] * std::exp(n0 - m) + pp.weight[1][i] * std::exp(n1 - m) +
                   pp.weight[2][i] * std::exp(n2 - m) + pp.weight[3][i] * std::exp(n3 - m);
  return m + std::log(s);
}

/// Copies the interior of a padded l array into a Field (ln q) of the map's size.
Field unpadField(const PaddedProblem& pp, const std::vector<double>& l);

/// Max relative residual |sum_nb a_nb e^(l_nb - l_c) - 1| over free cells with finite l.
double maxRelativeResidualPadded(const PaddedProblem& pp, const std::vector<double>& l);

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hbvp::detail
