#include "exact/log_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "kernels/level_memory.hpp"
#include "logspace/log_common.hpp"
#include "util/worst.hpp"

namespace hbvp::detail {
namespace {

constexpr std::uint32_t kNoParent = 0xffffffffu;
constexpr int kOpposite[4] = {1, 0, 3, 2};  // slots: 0 left, 1 right, 2 up, 3 down

// ln(e^a + e^b) without overflow; -inf when both are.
double logAdd(double a, double b) {
  const double m = std::max(a, b);
  if (m == kNegInf) return kNegInf;
  return m + std::log1p(std::exp(std::min(a, b) - m));
}

// A 2 x 2 block of free cells is a loop. Open maps have one within their first rows, so
// this scan, which touches no memory beyond the map, rejects them at no cost.
bool hasFreeSquare(const Problem& pb) {
  const int w = pb.width();
  for (int y = 0; y + 1 < pb.height(); ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      if (pb.nodes(x, y) == Node::Free && pb.nodes(x + 1, y) == Node::Free &&
          pb.nodes(x, y + 1) == Node::Free && pb.nodes(x + 1, y + 1) == Node::Free) {
        return true;
      }
    }
  }
  return false;
}

// Breadth first from every free cell next to a goal that no earlier search reached: each
// reached cell records its parent. A free neighbour already reached that is not the parent
// closes a loop, and the problem is not a tree: false.
bool buildForest(const PaddedTree& T, TreeScratch& s) {
  T.copyNodes(s.nodes);
  s.slot.assign(T.size(), 0);
  s.order.clear();
  s.parent.clear();
  s.up.clear();
  for (auto* v : {&s.order, &s.parent}) v->reserve(T.size());
  s.up.reserve(T.size());
  auto reach = [&](std::uint32_t c, std::uint32_t parent, int up) {
    s.order.push_back(c);
    s.parent.push_back(parent);
    s.up.push_back(static_cast<std::uint8_t>(up));
    s.slot[c] = static_cast<std::uint32_t>(s.order.size());
  };
  std::size_t head = 0;
  for (std::uint32_t g = 0; g < s.nodes.size(); ++g) {
    if (s.nodes[g] != Node::Goal) continue;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t r = T.next(g, k);
      if (s.nodes[r] != Node::Free || s.slot[r] != 0) continue;
      reach(r, kNoParent, 0);
      for (; head < s.order.size(); ++head) {
        const std::uint32_t c = s.order[head];
        for (int m = 0; m < 4; ++m) {
          const std::uint32_t t = T.next(c, m);
          if (s.nodes[t] != Node::Free) continue;
          if (s.slot[t] == 0) {
            reach(t, static_cast<std::uint32_t>(head), kOpposite[m]);
          } else if (s.slot[t] - 1 != s.parent[head]) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

}  // namespace

std::optional<Solution> solveLogTree(const Problem& problem, const SolverOptions& options,
                                     TreeScratch& s) {
  const Stopwatch clock;
  const PaddedTree T(problem);
  if (hasFreeSquare(problem) || !buildForest(T, s)) return std::nullopt;
  const std::size_t n = s.order.size();
  // Leaves first. With every child eliminated, q_child = alpha_child q_c + beta_child, so
  // eq. (2) at c reads D q_c = a_up q_parent + g + sum_child a_child beta_child, where
  // D = 1 - sum_child a_child alpha_child and g is the weight of c's goal neighbours (q = 1).
  // D >= a_up + the weights towards obstacles > 0 for eps < 2, and alpha lies in (0, 1]: the
  // factors stay O(1) however deep the tree. beta, which carries goals deep in a subtree to
  // the cells above them, can underflow and is kept as a logarithm. alpha[j] holds the sum
  // over the children until c's own alpha replaces it.
  s.alpha.assign(n, 0.0);
  s.log_beta.assign(n, kNegInf);
  for (std::size_t j = n; j-- > 0;) {
    const std::uint32_t c = s.order[j];
    const std::array<double, 4> a = T.weights(c);
    double g = 0.0;
    for (int k = 0; k < 4; ++k) g += s.nodes[T.next(c, k)] == Node::Goal ? a[k] : 0.0;
    const double d = 1.0 - s.alpha[j];
    if (g > 0.0) s.log_beta[j] = logAdd(s.log_beta[j], std::log(g));
    if (s.log_beta[j] > kNegInf) s.log_beta[j] -= std::log(d);
    const std::uint32_t p = s.parent[j];
    if (p == kNoParent) {
      s.alpha[j] = 0.0;
      continue;
    }
    s.alpha[j] = a[s.up[j]] / d;
    const double a_down = T.weights(s.order[p])[kOpposite[s.up[j]]];  // parent -> c
    s.alpha[p] += a_down * s.alpha[j];
    if (s.log_beta[j] > kNegInf) {
      s.log_beta[p] = logAdd(s.log_beta[p], std::log(a_down) + s.log_beta[j]);
    }
  }
  // Roots first: ln q_c = ln(alpha_c q_parent + beta_c); log_beta then holds ln q. A root has
  // no parent, and its q is its beta.
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t p = s.parent[j];
    if (p != kNoParent) {
      const double via_parent = std::log(s.alpha[j]) + s.log_beta[p];
      s.log_beta[j] = s.log_beta[j] == kNegInf ? via_parent : logAdd(via_parent, s.log_beta[j]);
    }
    s.log_beta[j] = std::min(s.log_beta[j], 0.0);  // q <= 1 (maximum principle), to rounding
  }
  // Eq. (2) on the stored values: every neighbour of a reached cell is its parent, a child, a
  // goal or an obstacle, so each tree edge's ratio e^(l_child - l_parent) serves both of its
  // ends, and the residual costs one exp per cell rather than four.
  LevelArray<double>& sum = s.alpha;  // alpha is no longer needed
  for (std::size_t j = 0; j < n; ++j) {
    const std::array<double, 4> a = T.weights(s.order[j]);
    double g = 0.0;
    for (int k = 0; k < 4; ++k) g += s.nodes[T.next(s.order[j], k)] == Node::Goal ? a[k] : 0.0;
    sum[j] = g > 0.0 ? g * std::exp(-s.log_beta[j]) : 0.0;
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t p = s.parent[j];
    if (p == kNoParent) continue;
    const double ratio = std::exp(s.log_beta[j] - s.log_beta[p]);  // q_c / q_parent
    sum[j] += T.weights(s.order[j])[s.up[j]] / ratio;
    sum[p] += T.weights(s.order[p])[kOpposite[s.up[j]]] * ratio;
  }
  double worst = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double r = std::abs(sum[j] - 1.0);
    raiseWorst(worst, r);
  }

  const int w = problem.width(), h = problem.height();
  Solution sol{Field{outputGrid(w, h, kNegInf)}, {}};
  for (int y = 0; y < h; ++y) {
    const std::uint32_t row = T.at(0, y);
    for (int x = 0; x < w; ++x) {
      const Node node = s.nodes[row + x];
      const std::uint32_t slot = s.slot[row + x];
      if (node == Node::Goal) {
        sol.field.log_q(x, y) = 0.0;
      } else if (slot != 0) {
        sol.field.log_q(x, y) = s.log_beta[slot - 1];
      }
    }
  }
  if (!exactReport(sol.report, SolvePath::ExactTree, options, worst, clock.ms(), w, h,
                   "the free cells reachable from the goals form a tree: solved exactly by "
                   "elimination along it, in log space")) {
    return std::nullopt;
  }
  return sol;
}

bool exactReport(SolveReport& rep, SolvePath path, const SolverOptions& options, double worst,
                 double time_ms, int width, int height, std::string note) {
  rep.method = Method::Hbvp;
  rep.criterion = options.criterion;
  rep.max_relative_residual = worst;
  const bool by_residual = options.criterion == StopCriterion::RelativeResidual;
  if (by_residual && !(worst <= options.tolerance)) return false;
  rep.reason = StopReason::Converged;
  rep.path = path;
  rep.residual = by_residual ? worst : 0.0;  // exact: no update left
  rep.history = {rep.residual};
  rep.time_ms = time_ms;
  rep.per_level = {{width, height, 0, rep.residual, time_ms}};
  rep.note = std::move(note);
  return true;
}

}  // namespace hbvp::detail
