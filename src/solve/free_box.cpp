// The free cells' bounding box (free_box.hpp).
#include "solve/free_box.hpp"

#include <algorithm>
#include <limits>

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
  if (x1 < x0 || (x0 == 0 && y0 == 0 && x1 == w - 1 && y1 == h - 1)) return std::nullopt;
  return CellBox{{x0, y0}, x1 - x0 + 1, y1 - y0 + 1};
}

Problem cropProblem(const Problem& pb, const CellBox& box) {
  Problem out;
  out.epsilon = pb.epsilon;
  out.direction = pb.direction;
  out.nodes = Grid<Node>(box.width, box.height);
  if (!pb.uniform()) out.direction_field = Grid<Vec2>(box.width, box.height);
  for (int y = 0; y < box.height; ++y) {
    for (int x = 0; x < box.width; ++x) {
      out.nodes(x, y) = pb.nodes(box.origin.x + x, box.origin.y + y);
      if (!pb.uniform())
        out.direction_field(x, y) = pb.direction_field(box.origin.x + x, box.origin.y + y);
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
  Field out{Grid<double>(width, height, -std::numeric_limits<double>::infinity())};
  for (int y = 0; y < box.height; ++y) {
    const double* src = &inner.log_q(0, y);
    std::copy(src, src + box.width, &out.log_q(box.origin.x, box.origin.y + y));
  }
  return out;
}

}  // namespace hbvp::detail
