#pragma once
// The mesh hierarchy {M_k} of the paper (section III) for any map size, and its transfer
// operators: R = full weighting, P = bilinear interpolation.
//
// Size handling (no padding to 2^k + 1): levels are vertex-centred in padded coordinates.
// Fine padded nodes 0..w+1 (0 and w+1 are the obstacle ghosts); coarse node I sits on fine
// node 2I, so a level of w interior nodes has w/2 coarse interior nodes (integer division) for
// both parities of w. When w is even the coarse ghost I = w/2 + 1 lies on fine node w + 2, one
// node outside the fine ghost: that node is outside the map and hence an obstacle, so this is
// the minimal padding "with obstacle cells" and costs no storage. Each axis coarsens on its
// own size, so non-square maps keep their aspect ratio and no level holds more than
// (w/2^k + 2)(h/2^k + 2) nodes.
#include <vector>

#include "hbvp/solver.hpp"
#include "qspace/q_level.hpp"

namespace hbvp::detail {

/// Largest eps used on a coarse level. Rediscretising eq. (1) on a grid of spacing 2^k gives
/// eps_k = 2^k eps (the convection term scales with h), capped here so that every coarse
/// stencil weight stays positive (the discrete maximum principle holds on every level).
inline constexpr double kMaxCoarseEpsilon = 1.9;

/// Levels finest first (levels[0] is the problem itself). Coarsening stops when a level has at
/// most `coarsest_cells` cells on its longer side, or when a side cannot be halved.
std::vector<QLevel> buildHierarchy(const Problem& problem, const PaperMultigridOptions& options);
/// The same in the buffers of `levels` (a Solver's kept levels; any sizes, or empty).
void buildHierarchy(const Problem& problem, const PaperMultigridOptions& options,
                    std::vector<QLevel>& levels);

/// coarse.f = 4 R fine.r on coarse free nodes, 0 on coarse fixed nodes. The factor 4 = (2h/h)^2
/// rescales the residual of the normalised fine equation to the coarse one.
void restrictResidual(const QLevel& fine, QLevel& coarse);

/// fine.u += P coarse.u on fine free nodes (eq. (8) with the interpolated coarse error).
void prolongAdd(const QLevel& coarse, QLevel& fine);

/// fine.u = Dirichlet data + P coarse.u on free nodes (FMG initial guess, Algorithm 1 line 5).
void prolongSolution(const QLevel& coarse, QLevel& fine);

}  // namespace hbvp::detail
