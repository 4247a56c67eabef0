#pragma once
// Initial estimate of l = ln q by a Dijkstra-like march from the goals (one pass, O(n log n)).
#include <cstdint>
#include <vector>

#include "logspace/log_common.hpp"

namespace hbvp::detail {

struct MarchResult {
  /// Padded indices of the free cells reachable from a goal, in the order they were finalized
  /// (goal side first, decreasing l). Every cell comes after at least one of its neighbours.
  std::vector<std::uint32_t> order;
  /// Padded l: 0 at goals, the estimate at reached free cells, -inf elsewhere.
  std::vector<double> l;
};

/// Marches outwards from the goals. A cell c is finalized from its finalized neighbours F
/// (largest q_p) and the weight A_U of its not yet finalized free neighbours, assuming each of
/// those is smaller than c by the same ratio x = q_c / q_p as c is smaller than p:
///   x = S + A_U x^2,  S = sum_F a_f q_f / q_p   =>  x = 2S / (1 + sqrt(1 - 4 A_U S)).
/// This is exact in a 1-wide corridor (x = 2 - sqrt 3 for eps = 0), where the naive
/// "finalized neighbours only" rule (x = S) loses a factor 1.07 per cell, i.e. e^330 on a
/// 4800-cell maze path.
MarchResult marchFromGoals(const PaddedProblem& pp);

/// The same march from arbitrary fixed cells: `done` marks cells with final values in `l`,
/// `seeds` lists those whose neighbours start the march. Stops before the first cell whose
/// value would fall below `stop_below`; cells not finalized are left at -inf. Appends the
/// finalized cells to `order`.
void marchFrom(const PaddedProblem& pp, std::vector<double>& l, std::vector<std::uint8_t>& done,
               const std::vector<std::uint32_t>& seeds, double stop_below,
               std::vector<std::uint32_t>& order);

}  // namespace hbvp::detail
