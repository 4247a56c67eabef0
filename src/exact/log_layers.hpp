#pragma once
// Exact solve of eq. (2) by block elimination along breadth-first layers, for maps whose free
// space is a tree of corridors wider than one cell (mazes such as epic/large_maze: 14-cell
// corridors). The tree solver (log_tree.hpp) needs single-cell corridors; this one groups the
// cells of each layer into small blocks instead:
// - Layer d holds the free cells at breadth-first distance d from the goals. The grid is
//   bipartite, so a cell's neighbours lie in layers d - 1 and d + 1 only.
// - The cells of layer d are grouped so that every group of layer d + 1 has all its layer-d
//   neighbours in one group (its parent), from the outermost layer inwards. In a corridor a
//   group is a cross-section; where corridors meet again (a loop), the groups on both sides
//   merge. Groups larger than kMaxLayerGroup end the attempt (open maps).
// - Eliminating the groups from the outermost inwards gives q_c = X_c q_parent, X_c dense,
//   m x n, with entries in [0, 1] (the probabilities of first reaching each parent cell), so
//   the factors stay well scaled however small q gets, like the tree solver's alpha.
// - From the goals outwards, q_c = X_c q_parent with one scale per group (q = e^s v, max v =
//   1): X and v are non-negative, so nothing cancels and ln q is exact to rounding at e^-3000
//   as at e^-1.
// Cost: O(sum m^2 n) over the groups. The field's relative residual is evaluated at the end;
// a RelativeResidual tolerance it does not meet, a group with values too far apart for one
// scale, too large a factor pool or elimination, or the time limit hand the map back to the
// iterative paths (docs/numerics.md, "Trees of corridors").
#include <cstdint>
#include <optional>

#include "hbvp/solver.hpp"
#include "kernels/level_memory.hpp"

namespace hbvp::detail {

/// Groups of more cells than this end the attempt: an open area, whose wavefronts are long.
inline constexpr int kMaxLayerGroup = 96;

/// Arrays of one layer solve, kept by a Solver between solves (level arrays: huge pages).
struct LayerScratch {
  LevelArray<Node> nodes;              // the padded map
  LevelArray<std::uint32_t> slot;      // per padded cell: 1 + its position, 0: not reached
  LevelArray<std::uint32_t> order;     // reached free cells, breadth first from the goals
  LevelArray<std::uint32_t> layer;     // per position
  LevelArray<std::uint32_t> link;      // per position: union-find parent, root, group id
  LevelArray<std::uint32_t> anchor;    // per position (group roots): a cell of the parent group
  LevelArray<std::uint32_t> id;        // per position (group roots): the group id
  LevelArray<std::uint32_t> place;     // per position: index within its group
  LevelArray<std::uint32_t> members;   // positions, group by group
  LevelArray<std::uint32_t> group_at;  // per group: first index in members (one past the end)
  LevelArray<std::uint32_t> parent;    // per group: the parent group (kNoGroup: the goals)
  LevelArray<std::size_t> x_at;        // per group: offset of X in `x` (one past the end)
  UninitialisedLevelArray<double> x;   // X of every group, row-major, m x n
  LevelArray<double> v;                // per member: q / e^scale (then its log)
  LevelArray<double> scale;            // per group: ln of its scale
};

/// The field of `problem` by elimination along its breadth-first layers, with a report that
/// says so; nullopt where the groups grow beyond kMaxLayerGroup, where one scale per group
/// cannot hold its values, or where the field does not meet a RelativeResidual tolerance.
std::optional<Solution> solveLogLayers(const Problem& problem, const SolverOptions& options,
                                       LayerScratch& scratch);

}  // namespace hbvp::detail
