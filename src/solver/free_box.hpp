#pragma once
// The part of a map a field can be non-trivial on: the bounding box of its goals and free
// cells. Outside it every cell is an obstacle, so q = 0 there, and the box's own edge sees the
// same q = 0 as the map's edge does: solving the box alone gives the map's field, with
// ln q = -inf outside. On maps drawn inside a larger canvas (turtlebot3_world: 7% of its cells
// in the box) the default solver's levels then cover the box only.
#include <optional>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"

namespace hbvp::detail {

/// The bounding box of the goals and free cells of `problem`, or nothing when it covers more
/// than half the map (cropping would cost about as much as it saves). A byte scan of each row
/// from both ends.
std::optional<CellBox> freeBox(const Problem& problem);
/// The sub-problem on `box` (cells, direction field), same eps and direction.
Problem cropProblem(const Problem& problem, const CellBox& box);
/// The part of `field` on `box`.
Field cropField(const Field& field, const CellBox& box);
/// A field of `width` x `height` cells holding `inner` on `box` and -inf elsewhere.
Field embedField(const Field& inner, const CellBox& box, int width, int height);

}  // namespace hbvp::detail
