// The exact solve of the coarsest Galerkin level (galerkin.hpp): a banded LU ordered along
// the level's longer side, so that the band is the shorter side plus one.
#include <algorithm>

#include "multigrid/galerkin.hpp"

namespace hbvp::detail {

void factorCoarsest(const GalerkinLevel& L, BandedLu& lu) {
  lu.by_rows = L.w <= L.h;
  const int inner = lu.by_rows ? L.w : L.h;  // the faster index
  lu.n = L.w * L.h;
  lu.band = inner + 1;
  const int width = 2 * lu.band + 1;
  lu.lu.assign(static_cast<std::size_t>(lu.n) * width, 0.0);
  lu.x.assign(static_cast<std::size_t>(lu.n), 0.0);
  lu.node.resize(static_cast<std::size_t>(lu.n));
  auto index = [&](int x, int y) {
    return lu.by_rows ? (y - 1) * L.w + (x - 1) : (x - 1) * L.h + (y - 1);
  };
  auto entry = [&](int i, int j) -> double& {
    return lu.lu[static_cast<std::size_t>(i) * width + (j - i + lu.band)];
  };
  for (int y = 1; y <= L.h; ++y) {
    for (int x = 1; x <= L.w; ++x) {
      const int i = index(x, y);
      const std::size_t C = L.at(x, y);
      lu.node[static_cast<std::size_t>(i)] = C;
      if (L.dinv[C] == 0.0) {
        entry(i, i) = 1.0;  // dead: identity row, its right-hand side is zeroed in the solve
        continue;
      }
      for (int k = 0; k < 9; ++k) {
        const int nx = x + kDx(k), ny = y + kDy(k);
        if (nx < 1 || nx > L.w || ny < 1 || ny > L.h) continue;
        entry(i, index(nx, ny)) += L.coef(k, C);
      }
    }
  }
  // Doolittle without pivoting, inside the band.
  for (int k = 0; k < lu.n; ++k) {
    double& pivot = entry(k, k);
    if (pivot == 0.0) pivot = 1.0;  // cannot happen for a live row of an M-matrix; be safe
    const int last = std::min(lu.n - 1, k + lu.band);
    for (int i = k + 1; i <= last; ++i) {
      double& lik = entry(i, k);
      if (lik == 0.0) continue;
      lik /= pivot;
      for (int j = k + 1; j <= last; ++j) entry(i, j) -= lik * entry(k, j);
    }
  }
}

void solveBanded(BandedLu& lu, const UninitialisedLevelArray<double>& f,
                 UninitialisedLevelArray<double>& u) {
  const int width = 2 * lu.band + 1;
  auto entry = [&](int i, int j) {
    return lu.lu[static_cast<std::size_t>(i) * width + (j - i + lu.band)];
  };
  for (int i = 0; i < lu.n; ++i) {
    double v = f[lu.node[static_cast<std::size_t>(i)]];
    for (int j = std::max(0, i - lu.band); j < i; ++j) v -= entry(i, j) * lu.x[j];
    lu.x[static_cast<std::size_t>(i)] = v;
  }
  for (int i = lu.n - 1; i >= 0; --i) {
    double v = lu.x[static_cast<std::size_t>(i)];
    for (int j = i + 1; j <= std::min(lu.n - 1, i + lu.band); ++j) v -= entry(i, j) * lu.x[j];
    lu.x[static_cast<std::size_t>(i)] = v / entry(i, i);
  }
  for (int i = 0; i < lu.n; ++i) u[lu.node[static_cast<std::size_t>(i)]] = lu.x[i];
}

}  // namespace hbvp::detail
