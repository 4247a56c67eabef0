#include "solve_oracle.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <vector>

namespace hbvp::testing {

Grid<double> directSolveQ(const Problem& pb) {
  const int w = pb.width(), h = pb.height();
  Grid<int> id(w, h, -1);
  int n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (pb.nodes(x, y) == Node::Free) id(x, y) = n++;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int r = id(x, y);
      if (r < 0) continue;
      t.emplace_back(r, r, 1.0);
      const Stencil s = pb.stencil(x, y);
      const int nx[4] = {x - 1, x + 1, x, x};
      const int ny[4] = {y, y, y - 1, y + 1};
      const double wt[4] = {s.left, s.right, s.up, s.down};
      for (int k = 0; k < 4; ++k) {
        const Node nd = pb.at({nx[k], ny[k]});
        if (nd == Node::Goal) b[r] += wt[k];
        if (nd == Node::Free) t.emplace_back(r, id(nx[k], ny[k]), -wt[k]);
      }
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  const Eigen::VectorXd q = lu.solve(b);
  Grid<double> out(w, h, 0.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (pb.nodes(x, y) == Node::Goal) out(x, y) = 1.0;
      if (id(x, y) >= 0) out(x, y) = q[id(x, y)];
    }
  }
  return out;
}

}  // namespace hbvp::testing
