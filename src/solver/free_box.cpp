// The free cells' bounding box (free_box.hpp).
#include "solver/free_box.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "kernels/level_memory.hpp"

namespace hbvp::detail {

std::optional<CellBox> freeBox(const Problem& pb) {
  const int w = pb.width(), h = pb.height();
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  for (int y = 0; y < h; ++y) {
    const Node* row = pb.nodes.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    int lo = 0;
    while (lo < w && row[lo] == Node::Obstacle) ++lo;
    if (lo == w) continue;
    int hi = w - 1;
    while (row[hi] == Node::Obstacle) --hi;
    x0 = std::min(x0, lo);
    x1 = std::max(x1, hi);
    y0 = std::min(y0, y);
    y1 = y;
  }
  if (x1 < x0) return std::nullopt;
  const CellBox box{{x0, y0}, x1 - x0 + 1, y1 - y0 + 1};
  // Cropping costs a copy of the problem and a second output field, while inside the box the
  // solver's row spans already skip the fixed row ends: it saves only the setup and first
  // touch of the cells cut off, about as much a cell as the copies cost. Only a box of at most
  // half the map saves clearly more than it costs (numerics.md, "The free cells' box first").
  constexpr double kMaxShare = 0.5;
  if (static_cast<double>(box.width) * box.height > kMaxShare * static_cast<double>(w) * h) {
    return std::nullopt;
  }
  return box;
}

Problem cropProblem(const Problem& pb, const CellBox& box) {
  Problem out;
  out.epsilon = pb.epsilon;
  out.direction = pb.direction;
  out.nodes = Grid<Node>(box.width, box.height);
  const bool dirs = !pb.direction_field.empty();
  if (dirs) out.direction_field = Grid<Vec2>(box.width, box.height);
  if (pb.weighted()) {
    out.costs = Grid<std::uint8_t>(box.width, box.height);
    out.cost_weight = pb.cost_weight;
  }
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      const int sx = box.origin.x + x, sy = box.origin.y + y;
      out.nodes(x, y) = pb.nodes(sx, sy);
      if (dirs) out.direction_field(x, y) = pb.direction_field(sx, sy);
      if (pb.weighted()) out.costs(x, y) = pb.costs(sx, sy);
    }
  }
  return out;
}

Field cropField(const Field& f, const CellBox& box) {
  Field out{Grid<double>(box.width, box.height)};
  for (int y = 0; y < box.height; ++y) {
    const double* src = &f.log_q(box.origin.x, box.origin.y + y);
    std::copy(src, src + box.width, &out.log_q(0, y));
  }
  return out;
}

Field embedField(const Field& inner, const CellBox& box, int width, int height) {
  // Appended row by row into advised memory (level_memory.hpp): the output is written once.
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  std::vector<double> values =
      outputValues(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  const auto w = static_cast<std::size_t>(width);
  values.insert(values.end(), static_cast<std::size_t>(box.origin.y) * w, kNegInf);
  for (int y = 0; y < box.height; ++y) {
    const double* src = &inner.log_q(0, y);
    values.insert(values.end(), static_cast<std::size_t>(box.origin.x), kNegInf);
    values.insert(values.end(), src, src + box.width);
    values.insert(values.end(), static_cast<std::size_t>(width - box.origin.x - box.width),
                  kNegInf);
  }
  values.insert(values.end(), static_cast<std::size_t>(height - box.origin.y - box.height) * w,
                kNegInf);
  return Field{Grid<double>::fromValues(width, height, std::move(values))};
}

}  // namespace hbvp::detail
