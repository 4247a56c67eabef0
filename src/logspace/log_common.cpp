#include "logspace/log_common.hpp"
#include "kernels/level_memory.hpp"
#include "util/worst.hpp"

namespace hbvp::detail {

void PaddedProblem::assign(const Problem& problem) {
  width = problem.width() + 2;
  height = problem.height() + 2;
  nodes.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), Node::Obstacle);
  for (auto& w : weight) w.assign(nodes.size(), 0.0);
  offset[0] = -1;
  offset[1] = 1;
  offset[2] = -static_cast<std::ptrdiff_t>(width);
  offset[3] = static_cast<std::ptrdiff_t>(width);
  for (int y = 0; y < problem.height(); ++y) {
    for (int x = 0; x < problem.width(); ++x) {
      const std::size_t i = index(x, y);
      nodes[i] = problem.nodes(x, y);
      if (nodes[i] != Node::Free) continue;
      const Stencil s = problem.stencil(x, y);
      weight[0][i] = s.left;
      weight[1][i] = s.right;
      weight[2][i] = s.up;
      weight[3][i] = s.down;
    }
  }
}

Field unpadField(const PaddedProblem& pp, const std::vector<double>& l) {
  const int w = pp.width - 2, h = pp.height - 2;
  Field f{outputGrid(w, h, kNegInf)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) f.log_q(x, y) = l[pp.index(x, y)];
  }
  return f;
}

double maxRelativeResidualPadded(const PaddedProblem& pp, const std::vector<double>& l) {
  double worst = 0.0;
  for (std::size_t i = 0; i < pp.size(); ++i) {
    if (pp.nodes[i] != Node::Free || !std::isfinite(l[i])) continue;
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) {
      sum += pp.weight[k][i] *
             std::exp(l[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + pp.offset[k])] -
                      l[i]);
    }
    const double r = std::abs(sum - 1.0);
    raiseWorst(worst, r);
  }
  return worst;
}

}  // namespace hbvp::detail
