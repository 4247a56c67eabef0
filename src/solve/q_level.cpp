#include "solve/q_level.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "hbvp/reachability.hpp"
#include "solve/relax.hpp"

namespace hbvp::detail {

void allocateLevel(QLevel& L, int w, int h) {
  L.w = w;
  L.h = h;
  L.stride = w + 2;
  const std::size_t n = L.padded();
  for (std::vector<double>* a : {&L.u, &L.f, &L.r, &L.prev, &L.mask}) {
    a->assign(n, 0.0);
  }
  L.node.assign(n, Node::Obstacle);
  L.reach.assign(n, 0);
}

QLevel allocateLevel(int w, int h) {
  QLevel L;
  allocateLevel(L, w, h);
  return L;
}

void finishLevel(QLevel& L, double epsilon, Vec2 direction,
                 const std::vector<Vec2>& direction_field) {
  L.epsilon = epsilon;
  L.uniform = direction_field.empty();
  L.s = stencilFor(epsilon, direction);
  const std::size_t n = L.padded();
  if (!L.uniform) {
    for (std::vector<double>* a : {&L.wl, &L.wr, &L.wu, &L.wd}) a->assign(n, 0.0);
  }
  for (int py = 1; py <= L.h; ++py) {
    for (int px = 1; px <= L.w; ++px) {
      const std::size_t i = L.at(px, py);
      const bool is_free = L.node[i] == Node::Free;
      const double m = is_free ? 1.0 : 0.0;
      L.mask[i] = m;
      L.u[i] = L.node[i] == Node::Goal ? 1.0 : 0.0;
      if (!L.uniform && is_free) {
        const Stencil s = stencilFor(epsilon, direction_field[i]);
        L.wl[i] = s.left;
        L.wr[i] = s.right;
        L.wu[i] = s.up;
        L.wd[i] = s.down;
      }
    }
  }
  // Reachability on this level: free nodes 4-connected to a goal (the rest keep q = 0).
  std::vector<std::size_t>& stack = L.stack;
  stack.clear();
  std::fill(L.reach.begin(), L.reach.end(), std::uint8_t{0});
  for (std::size_t i = 0; i < n; ++i) {
    if (L.node[i] == Node::Goal) stack.push_back(i);
  }
  const std::ptrdiff_t offs[4] = {1, -1, L.stride, -L.stride};
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::ptrdiff_t o : offs) {
      const std::size_t j = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + o);
      if (L.node[j] != Node::Free || L.reach[j]) continue;  // ghosts are Obstacle
      L.reach[j] = 1;
      stack.push_back(j);
    }
  }
}

void makeFineLevel(const Problem& pb, QLevel& L) {
  allocateLevel(L, pb.width(), pb.height());
  std::vector<Vec2> dirs;
  if (!pb.uniform()) dirs.assign(L.padded(), pb.direction);
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      const std::size_t i = L.at(x + 1, y + 1);
      L.node[i] = pb.nodes(x, y);
      if (!pb.uniform()) dirs[i] = pb.direction_field(x, y);
    }
  }
  finishLevel(L, pb.epsilon, pb.direction, dirs);
}

QLevel makeFineLevel(const Problem& pb) {
  QLevel L;
  makeFineLevel(pb, L);
  return L;
}

Field toField(const QLevel& L) {
  // As Field::fromQ, without the intermediate grid of q: the output is the one fresh array.
  Field f{Grid<double>(L.w, L.h)};
  const double ninf = -std::numeric_limits<double>::infinity();
  for (int y = 0; y < L.h; ++y) {
    for (int x = 0; x < L.w; ++x) {
      const std::size_t i = L.at(x + 1, y + 1);
      const bool keep = L.node[i] == Node::Goal || L.reach[i];
      const double q = keep ? L.u[i] : 0.0;
      f.log_q(x, y) = q > 0.0 ? std::log(q) : ninf;
    }
  }
  return f;
}

namespace {

constexpr double kNormalQ = 1e-290;  // far above the subnormals (2.2e-308)

template <bool kUniform>
double maxRelativeResidualImpl(const QLevel& L) {
  const double* __restrict u = L.u.data();
  const std::uint8_t* __restrict reach = L.reach.data();
  const std::ptrdiff_t s = L.stride;
  double worst = 0.0;
  for (int py = 1; py <= L.h; ++py) {
    const std::ptrdiff_t b = static_cast<std::ptrdiff_t>(L.at(1, py));
    for (std::ptrdiff_t i = b; i < b + L.w; ++i) {
      const double c = u[i];
      if (!reach[i] || !(c > 0.0)) continue;  // ln q = -inf (or NaN): no residual
      double wl = L.s.left, wr = L.s.right, wu = L.s.up, wd = L.s.down;
      if constexpr (!kUniform) {
        wl = L.wl[i];
        wr = L.wr[i];
        wu = L.wu[i];
        wd = L.wd[i];
      }
      const double l = std::max(u[i - 1], 0.0), r = std::max(u[i + 1], 0.0);
      const double up = std::max(u[i - s], 0.0), dn = std::max(u[i + s], 0.0);
      // Near underflow the products w q_nb would round to the subnormal grid; the ratios
      // q_nb / q_c are exact to an ulp, as the field's exp(l_nb - l_c) is.
      const double rel =
          c >= kNormalQ
              ? std::abs(wl * l + wr * r + wu * up + wd * dn - c) / c
              : std::abs(wl * (l / c) + wr * (r / c) + wu * (up / c) + wd * (dn / c) - 1.0);
      if (!(rel <= worst)) worst = rel;  // keeps NaN
    }
  }
  return worst;
}

}  // namespace

double maxRelativeResidual(const QLevel& L) {
  // The free 4-neighbours of a reachable node are reachable, and its other neighbours hold
  // 0 or 1; so without negative q at reachable nodes and without q below kNormalQ, the cycle
  // norm's sums (relativeResidual, eight nodes per vector, 6x faster) are these exactly.
  const RelativeResidual rr = relativeResidual(L);
  if (rr.negative == 0 && rr.min_q >= kNormalQ) return rr.max;
  return L.uniform ? maxRelativeResidualImpl<true>(L) : maxRelativeResidualImpl<false>(L);
}

double paperSorOmega(int m, int n) {
  if (m * static_cast<long long>(n) <= 1) return 1.0;
  const double c = std::cos(std::numbers::pi / m) + std::cos(std::numbers::pi / n);
  return 4.0 / (2.0 + std::sqrt(std::max(0.0, 4.0 - c * c)));
}

double stencilSorOmega(const QLevel& L) {
  if (!L.uniform || static_cast<long long>(L.w) * L.h <= 1) return 1.0;
  const double c = 4.0 * (std::sqrt(L.s.left * L.s.right) * std::cos(std::numbers::pi / L.w) +
                          std::sqrt(L.s.up * L.s.down) * std::cos(std::numbers::pi / L.h));
  return 4.0 / (2.0 + std::sqrt(std::max(0.0, 4.0 - c * c)));
}

}  // namespace hbvp::detail
