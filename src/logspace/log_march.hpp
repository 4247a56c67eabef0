#pragma once
// Initial estimate of l = ln q by a Dijkstra-like march from the goals (one pass, O(n log n)).
#include <cstdint>
#include <utility>
#include <vector>

#include "logspace/log_common.hpp"

namespace hbvp::detail {

/// Marches outwards from fixed cells (a Dijkstra-like pass, binary heap). A free cell c is
/// finalized from its known neighbours (finalized ones, and front cells that already hold a
/// tentative value; largest q_p) and the weight A_U of the rest, assuming each of those is
/// smaller than c by the same ratio x = q_c / q_p as c is smaller than p:
///   x = S + A_U x^2,  S = sum_known a q / q_p   =>  x = 2S / (1 + sqrt(1 - 4 A_U S)).
/// This is exact in a 1-wide corridor (x = 2 - sqrt 3 for eps = 0), where the naive
/// "finalized neighbours only" rule (x = S) loses a factor 1.07 per cell, i.e. e^330 on a
/// 4800-cell maze path. In open areas it is far too pessimistic (see log_bands.hpp).
///
/// `done` marks cells with final values in `l`,
/// `seeds` lists those whose neighbours start the march. Stops before the first cell whose
/// value would fall below `stop_below`; cells not finalized are left at -inf. Appends the
/// finalized cells to `order`.
/// The march's own memory, kept across the band sweep's many marches so that they allocate
/// nothing.
struct MarchScratch {
  std::vector<std::pair<double, std::uint32_t>> heap;  // (tentative l, padded index), max-heap
  std::vector<std::uint32_t> touched;
};

void marchFrom(const PaddedProblem& pp, std::vector<double>& l, std::vector<std::uint8_t>& done,
               const std::vector<std::uint32_t>& seeds, double stop_below,
               std::vector<std::uint32_t>& order, MarchScratch& scratch);

}  // namespace hbvp::detail
