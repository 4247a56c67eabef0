#pragma once
// Local relaxation at the goal: Brandt's remedy for a singularity that the coarse grids cannot
// resolve (A. Brandt, "Multi-level adaptive solutions to boundary-value problems", Math. Comp.
// 31, 1977, section 8). A goal of a few cells is a point source of q: q falls from 1 at the
// goal to about 0.4 one cell away, a kink that no coarser grid represents. The FMG start is
// therefore off by up to 0.27 in q next to the goal (measured: 513^2 random-block map), while
// elsewhere it is within 1e-5, and the error of the first fine cycles stays there; extra
// Gauss-Seidel sweeps over a small box around the goal remove it for the cost of a few hundred
// nodes (PaperMultigridOptions::goal_sweeps).
#include <cstddef>
#include <vector>

#include "qspace/q_level.hpp"

namespace hbvp::detail {

/// Goal regions whose boundary (goal cells with a free 4-neighbour) has more cells than this
/// get no local relaxation: a large goal is no point source, and its boundary is as well
/// resolved by the coarse grids as an obstacle's.
inline constexpr int kMaxPointGoalCells = 64;

/// `nodes` = the free nodes of `level` (finishLevel done) within `radius` cells (Chebyshev
/// distance) of a goal boundary cell, row by row; empty when there are more than kMaxPointGoalCells
/// such cells.
void findGoalNeighbourhood(const QLevel& level, int radius, std::vector<std::size_t>& nodes);

/// `sweeps` lexicographic Gauss-Seidel sweeps of eq. (2) over `nodes` (a solution level:
/// f = 0).
void relaxGoalNeighbourhood(QLevel& level, const std::vector<std::size_t>& nodes, int sweeps);

}  // namespace hbvp::detail
