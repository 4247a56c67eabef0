#pragma once
// Internal: conservative segment test on the grid (supercover).
#include "hbvp/geometry.hpp"
#include "hbvp/problem.hpp"

namespace hbvp::detail {

/// True when every cell whose closed square [x-0.5, x+0.5] x [y-0.5, y+0.5], grown by
/// `margin` cells, meets the segment a-b is traversable (inside the map, not an obstacle).
/// A segment through a lattice corner therefore needs all cells around that corner free, so a
/// diagonal crossing never cuts a blocked corner. Row scan: O(rows spanned + cells touched).
bool segmentFree(const Problem& problem, GridPoint a, GridPoint b, double margin = 1e-9);

}  // namespace hbvp::detail
