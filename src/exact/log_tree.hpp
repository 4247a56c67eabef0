#pragma once
// Exact solve of eq. (2) where the free cells reachable from the goals form a tree (no loop
// through free cells: perfect mazes such as Moving AI's maze512-*). Gaussian elimination
// from the leaves produces no fill-in on a tree, and in the form q_c = alpha_c q_parent +
// beta_c its factors are well scaled however small q gets, so ln q follows in one pass from
// the roots: O(n), exact to rounding, where iterative solvers need hundreds of band solves
// (docs/numerics.md, "Trees first").
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hbvp/solver.hpp"
#include "kernels/level_memory.hpp"

namespace hbvp::detail {

/// The problem on the padded grid, with the stencil of padded cell c. Not PaddedProblem
/// (log_common.hpp): its four per-cell weight arrays would be 32 bytes a cell to fill and
/// first-touch, where a uniform stencil needs none.
struct PaddedTree {
  const Problem& pb;
  int pw;  // padded width
  std::array<std::ptrdiff_t, 4> offset;
  std::array<double, 4> uniform;

  explicit PaddedTree(const Problem& problem)
      : pb(problem),
        pw(problem.width() + 2),
        offset{-1, 1, -static_cast<std::ptrdiff_t>(problem.width() + 2), problem.width() + 2} {
    const Stencil s = problem.stencil(0, 0);
    uniform = {s.left, s.right, s.up, s.down};
  }
  std::size_t size() const { return static_cast<std::size_t>(pw) * (pb.height() + 2); }
  std::uint32_t at(int x, int y) const { return static_cast<std::uint32_t>((y + 1) * pw + x + 1); }
  std::array<double, 4> weights(std::uint32_t c) const {
    if (pb.uniform()) return uniform;
    const Stencil s = pb.stencil(static_cast<int>(c % pw) - 1, static_cast<int>(c / pw) - 1);
    return {s.left, s.right, s.up, s.down};
  }
  std::uint32_t next(std::uint32_t c, int k) const {
    return static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(c) + offset[k]);
  }
  /// `nodes` = the padded map (its ring obstacle).
  void copyNodes(LevelArray<Node>& nodes) const {
    nodes.assign(size(), Node::Obstacle);
    for (int y = 0; y < pb.height(); ++y) {
      std::copy_n(&pb.nodes(0, y), pb.width(), nodes.begin() + at(0, y));
    }
  }
};

/// Arrays of one tree solve, kept by a Solver between solves. Cells are indices into the map
/// padded by one obstacle ring, so neighbour k of c is c + offset[k] without bounds checks.
/// Level arrays (huge pages, kernels/level_memory.hpp): a first `hbvp plan` on a maze otherwise
/// spends most of its solve in small-page faults. Position arrays are reserved for every cell
/// up front, so that they never grow by reallocation.
struct TreeScratch {
  LevelArray<Node> nodes;            // the padded map
  LevelArray<std::uint32_t> slot;    // per padded cell: 1 + its position, 0: not reached
  LevelArray<std::uint32_t> order;   // reached free cells, breadth first from each root
  LevelArray<std::uint32_t> parent;  // per position: the parent's position, kNoParent at roots
  LevelArray<std::uint8_t> up;       // per position: the neighbour slot of the parent
  LevelArray<double> alpha;          // per position: q_c = alpha q_parent + beta
  LevelArray<double> log_beta;       // per position: ln beta (-inf: no goal in the subtree)
};

/// The report of an exact elimination (this solver or the layer solver, log_layers.hpp) whose
/// field has relative residual `worst`; false when a RelativeResidual tolerance is not met
/// (the field is then not kept).
bool exactReport(SolveReport& rep, SolvePath path, const SolverOptions& options, double worst,
                 double time_ms, int width, int height, std::string note);

/// The field of `problem` when its reachable free cells form a forest whose trees each touch a
/// goal (every reachable cell does), with a report that says so; nullopt when a loop of free
/// cells exists (found early on open maps: the first loop ends the search), or when the exact
/// field's relative residual does not meet a RelativeResidual tolerance below rounding level.
std::optional<Solution> solveLogTree(const Problem& problem, const SolverOptions& options,
                                     TreeScratch& scratch);

}  // namespace hbvp::detail
