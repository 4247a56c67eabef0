#include "logspace/w_system.hpp"

#include <algorithm>
#include <cmath>

#include "util/worst.hpp"

namespace hbvp::detail {

bool WSystem::build(const PaddedProblem& pp, const std::vector<std::uint32_t>& order,
                    const std::vector<double>& fixed, std::vector<std::uint32_t>& compact,
                    const std::function<bool()>& stop) {
  n = order.size();
  constexpr std::uint32_t kNone = 0xffffffffu;
  // The fills first (most of a large build's time, first touch included), asking `stop`
  // between them, before `compact` is touched.
  for (int k = 0; k < 4; ++k) {
    if (stop && stop()) return false;
    nb[k].assign(n + 1, static_cast<std::uint32_t>(n));
    a[k].assign(n + 1, 0.0);
    b[k].assign(n + 1, 0.0);
    fixed_weight[k].assign(n + 1, 0.0);
    fixed_l[k].assign(n + 1, 0.0);
  }
  rhs.assign(n + 1, 0.0);
  inv_diag.assign(n + 1, 0.0);
  scratch_.assign(n + 1, 0.0);
  if (stop && stop()) return false;
  if (compact.size() != pp.size()) compact.assign(pp.size(), kNone);
  cell.assign(n + 1, 0);
  for (std::size_t pos = 0; pos < n; ++pos) {
    const std::size_t j = n - 1 - pos;
    cell[j] = order[pos];
    compact[order[pos]] = static_cast<std::uint32_t>(j);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = cell[j];
    for (int k = 0; k < 4; ++k) {
      const std::size_t t = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + pp.offset[k]);
      if (compact[t] != kNone) {
        nb[k][j] = compact[t];
        a[k][j] = pp.weight[k][i];
      } else if (pp.nodes[t] != Node::Obstacle && fixed[t] > kNegInf) {
        fixed_weight[k][j] = pp.weight[k][i];
        fixed_l[k][j] = fixed[t];
      }
    }
  }
  for (std::size_t j = 0; j < n; ++j) compact[cell[j]] = kNone;  // leave the scratch clean
  // DILU: D_j = 1 - sum_{earlier nb m} A_jm A_mj / D_m, and A_jm A_mj = b_jm b_mj = a_jm a_mj
  // does not depend on l, so this is done once.
  constexpr int opposite[4] = {1, 0, 3, 2};
  for (std::size_t j = 0; j < n; ++j) {
    double d = 1.0;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t m = nb[k][j];
      if (m < j) d -= a[k][j] * a[opposite[k]][m] * inv_diag[m];
    }
    inv_diag[j] = 1.0 / d;
  }
  return true;
}

void WSystem::reserve(std::size_t size) {
  cell.reserve(size);
  for (int k = 0; k < 4; ++k) {
    nb[k].reserve(size);
    for (auto* v : {&a[k], &b[k], &fixed_weight[k], &fixed_l[k]}) v->reserve(size);
  }
  for (auto* v : {&rhs, &inv_diag, &scratch_}) v->reserve(size);
}

double WSystem::setCoefficients(const std::vector<double>& l) {
  double worst = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double lj = l[j];
    if (lj == kNegInf) {  // a cell treated as q = 0 (failed band cell): identity row
      for (int k = 0; k < 4; ++k) b[k][j] = 0.0;
      rhs[j] = 0.0;
      continue;
    }
    double s = 0.0;
    for (int k = 0; k < 4; ++k) {
      // Guarded: 0 * inf would be NaN.
      if (fixed_weight[k][j] > 0.0) s += fixed_weight[k][j] * std::exp(fixed_l[k][j] - lj);
      const double v = a[k][j] * std::exp(l[nb[k][j]] - lj);  // l[n] = -inf: v = 0
      b[k][j] = v;
      s += v;
    }
    rhs[j] = s - 1.0;
    const double r = std::abs(s - 1.0);
    raiseWorst(worst, r);
  }
  return worst;
}

void WSystem::multiply(const std::vector<double>& x, std::vector<double>& y) const {
  for (std::size_t j = 0; j < n; ++j) {
    y[j] = x[j] - b[0][j] * x[nb[0][j]] - b[1][j] * x[nb[1][j]] - b[2][j] * x[nb[2][j]] -
           b[3][j] * x[nb[3][j]];
  }
  y[n] = 0.0;
}

void WSystem::precondition(const std::vector<double>& v, std::vector<double>& z) const {
  // Branch-free triangular solves: the scratch y and the output z start at 0, so the entries
  // not yet computed in each pass contribute nothing (L and U need no separate storage).
  std::vector<double>& y = scratch_;
  std::fill(y.begin(), y.end(), 0.0);
  for (std::size_t j = 0; j < n; ++j) {  // (D + L) y = v
    y[j] = (v[j] + b[0][j] * y[nb[0][j]] + b[1][j] * y[nb[1][j]] + b[2][j] * y[nb[2][j]] +
            b[3][j] * y[nb[3][j]]) *
           inv_diag[j];
  }
  std::fill(z.begin(), z.end(), 0.0);
  for (std::size_t j = n; j-- > 0;) {  // (I + D^-1 U) z = y
    z[j] = y[j] + (b[0][j] * z[nb[0][j]] + b[1][j] * z[nb[1][j]] + b[2][j] * z[nb[2][j]] +
                   b[3][j] * z[nb[3][j]]) *
                      inv_diag[j];
  }
}

}  // namespace hbvp::detail
