#include "qspace/q_level.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "hbvp/costs.hpp"
#include "hbvp/reachability.hpp"
#include "qspace/relax.hpp"
#include "util/worst.hpp"

namespace hbvp::detail {

void allocateLevel(QLevel& L, int w, int h, bool rhs) {
  const bool same_shape = L.w == w && L.h == h && L.r.size() == L.padded();
  L.w = w;
  L.h = h;
  L.stride = w + 2;
  const std::size_t n = L.padded();
  if (rhs) {
    L.f.assign(n, 0.0);
  } else {
    L.f.clear();  // keeps the capacity, which is not touched again
  }
  // Arrays whose interior is written before it is read (finishLevel writes u and mask on every
  // interior node, residual() r, and prev is copied from u before takeChange), and whose ghosts
  // no pass writes: a level of the same shape keeps them as they are (r and prev were 0.2 ms of
  // a kept 513^2 solve), another gets zero ghosts and an interior left as it comes.
  if (!same_shape) {
    for (UninitialisedLevelArray<double>* a : {&L.u, &L.mask, &L.r, &L.prev}) {
      sizeWithZeroGhosts(*a, L);  // L.w, L.h and L.stride are the new shape's
    }
  }
  L.node.assign(n, Node::Obstacle);
  L.reach.assign(n, 0);
}

QLevel allocateLevel(int w, int h) {
  QLevel L;
  allocateLevel(L, w, h);
  return L;
}

namespace {

std::uint32_t findRoot(LevelArray<NodeRun>& runs, std::uint32_t r) {
  while (runs[r].parent != r) {
    runs[r].parent = runs[runs[r].parent].parent;  // path halving
    r = runs[r].parent;
  }
  return r;
}

// The first padded column from px up to `end` (exclusive; returned if none) whose node is
// Free (`free`) or is not. Eight nodes per 64-bit word where the word stays inside the row
// (little-endian: the lowest byte is the first node); node by node, finding the runs was half
// of finishLevel on a 513^2 random map.
int nextNode(const Node* row, int px, int end, bool free) {
  static_assert(sizeof(Node) == 1 && static_cast<int>(Node::Free) == 0);
  constexpr std::uint64_t kOnes = 0x0101010101010101u, kHigh = 0x8080808080808080u;
  for (; std::endian::native == std::endian::little && px + 8 <= end; px += 8) {
    std::uint64_t w;
    std::memcpy(&w, row + px, sizeof w);
    // free: the lowest byte that is 0 (the borrow can only mark bytes above it).
    const std::uint64_t hit = free ? (w - kOnes) & ~w & kHigh : w;
    if (hit != 0) return px + (std::countr_zero(hit) >> 3);
  }
  while (px < end && (row[px] == Node::Free) != free) ++px;
  return px;
}

// Marks L.reach on the free nodes 4-connected to the goals in L.goals by connected-component
// labelling of runs: the free runs of each row, joined (union-find) with the runs of the row
// above that they overlap, then every component next to a goal marked. Linear in the nodes
// with a small constant (one byte loop per row, work per run otherwise), where a flood fill
// tests four neighbours per node and, on random-block maps, pushes most of them: measured
// 2.7 ns per node for a scanline fill at 513^2.
void markReachable(QLevel& L) {
  LevelArray<NodeRun>& runs = L.runs;
  std::vector<std::uint32_t>& first = L.row_runs;  // first run of each padded row
  runs.clear();
  first.assign(static_cast<std::size_t>(L.h) + 2, 0);
  const Node* node = L.node.data();
  for (int py = 1; py <= L.h; ++py) {
    first[static_cast<std::size_t>(py)] = static_cast<std::uint32_t>(runs.size());
    const Node* row = node + L.at(0, py);
    for (int px = nextNode(row, 1, L.w + 1, true); px <= L.w;) {
      const int hi = nextNode(row, px + 1, L.w + 1, false) - 1;  // the right ghost stops it
      const auto r = static_cast<std::uint32_t>(runs.size());
      runs.push_back({px, hi, r, 0});
      px = nextNode(row, hi + 2, L.w + 1, true);
    }
  }
  first[static_cast<std::size_t>(L.h) + 1] = static_cast<std::uint32_t>(runs.size());
  for (int py = 2; py <= L.h; ++py) {  // join each row's runs with the overlapping ones above
    std::uint32_t a = first[static_cast<std::size_t>(py) - 1];
    std::uint32_t c = first[static_cast<std::size_t>(py)];
    const std::uint32_t a_end = c, c_end = first[static_cast<std::size_t>(py) + 1];
    while (a < a_end && c < c_end) {
      if (runs[a].lo <= runs[c].hi && runs[c].lo <= runs[a].hi) {
        const std::uint32_t ra = findRoot(runs, a), rc = findRoot(runs, c);
        if (ra != rc) runs[std::max(ra, rc)].parent = std::min(ra, rc);
      }
      if (runs[a].hi < runs[c].hi) {
        ++a;
      } else {
        ++c;
      }
    }
  }
  // The components next to a goal: the run holding each free 4-neighbour of a goal.
  const std::size_t s = static_cast<std::size_t>(L.stride);
  for (const std::size_t g : L.goals) {
    for (const std::size_t j : {g - 1, g + 1, g - s, g + s}) {  // ghosts are Obstacle
      if (node[j] != Node::Free) continue;
      const int px = static_cast<int>(j % s), py = static_cast<int>(j / s);
      const auto b = runs.begin() + first[static_cast<std::size_t>(py)];
      const auto e = runs.begin() + first[static_cast<std::size_t>(py) + 1];
      const auto it = std::upper_bound(b, e, px, [](int x, const NodeRun& r) { return x < r.lo; });
      runs[findRoot(runs, static_cast<std::uint32_t>(it - 1 - runs.begin()))].reached = 1;
    }
  }
  std::uint8_t* reach = L.reach.data();
  for (int py = 1; py <= L.h; ++py) {
    for (std::uint32_t r = first[static_cast<std::size_t>(py)];
         r < first[static_cast<std::size_t>(py) + 1]; ++r) {
      if (runs[findRoot(runs, r)].reached == 0) continue;
      std::fill(reach + L.at(runs[r].lo, py), reach + L.at(runs[r].hi, py) + 1, std::uint8_t{1});
    }
  }
}

}  // namespace

void liveColumns(const double* live, std::ptrdiff_t stride, int w, int h, int first, int last,
                 std::vector<ColumnSpan>& spans) {
  spans.resize(static_cast<std::size_t>(h) + 2);  // rows 0 and h + 1 (ghosts) stay empty
  for (int py = std::max(first, 1); py <= std::min(last, h); ++py) {
    const double* row = live + py * stride;
    int lo = 1, hi = w;
    while (lo <= w && row[lo] == 0.0) ++lo;
    while (hi >= lo && row[hi] == 0.0) --hi;
    spans[static_cast<std::size_t>(py)] = {lo, hi};
  }
}

void finishLevel(QLevel& L, double epsilon, Vec2 direction, const std::vector<Stencil>& stencils) {
  L.epsilon = epsilon;
  L.uniform = stencils.empty();
  L.s = stencilFor(epsilon, direction);
  const std::size_t n = L.padded();
  if (!L.uniform) {
    for (LevelArray<double>* a : {&L.wl, &L.wr, &L.wu, &L.wd}) a->assign(n, 0.0);
  }
  for (int py = 1; py <= L.h; ++py) {
    const std::size_t b = L.at(1, py);
    for (std::size_t i = b; i < b + static_cast<std::size_t>(L.w); ++i) {  // vectorised
      L.mask[i] = L.node[i] == Node::Free ? 1.0 : 0.0;
      L.u[i] = L.node[i] == Node::Goal ? 1.0 : 0.0;
    }
    if (L.uniform) continue;
    for (std::size_t i = b; i < b + static_cast<std::size_t>(L.w); ++i) {
      if (L.node[i] != Node::Free) continue;
      const Stencil& s = stencils[i];
      L.wl[i] = s.left;
      L.wr[i] = s.right;
      L.wu[i] = s.up;
      L.wd[i] = s.down;
    }
  }
  // The goals (memchr: they are few, and it scans 32 or 64 nodes per step).
  L.goals.clear();
  const auto* nodes = reinterpret_cast<const unsigned char*>(L.node.data());
  for (std::size_t i = 0; i < n; ++i) {
    const void* hit = std::memchr(nodes + i, static_cast<int>(Node::Goal), n - i);
    if (hit == nullptr) break;
    i = static_cast<std::size_t>(static_cast<const unsigned char*>(hit) - nodes);
    L.goals.push_back(i);
  }
  liveColumns(L.mask.data(), L.stride, L.w, L.h, 1, L.h, L.live);
  // Reachability on this level: free nodes 4-connected to a goal (the rest keep q = 0).
  std::fill(L.reach.begin(), L.reach.end(), std::uint8_t{0});
  markReachable(L);
}

std::optional<Gauge> symmetricGauge(const Problem& pb) {
  if (pb.epsilon == 0.0 || !pb.uniform()) return std::nullopt;
  const Stencil s = stencilFor(pb.epsilon, pb.direction);
  Gauge g;
  g.ax = 0.5 * std::log(s.left / s.right);
  g.ay = 0.5 * std::log(s.up / s.down);
  if (!g.drift()) return std::nullopt;
  g.x0 = 0.5 * (pb.width() + 1);
  g.y0 = 0.5 * (pb.height() + 1);
  // u <= max over the goals of 1 / g (the gauged weights sum to less than 1), so the shift
  // puts the largest goal value at e^kRangeShift, as the plain attempt's range shift does: the
  // rest of double's range lies below it. In open space u falls by |ax| a cell along x and |ay|
  // along y away from the goal (the absorption of the gauged stencil), so a corner farther than
  // kRangeShift + 700 from every goal by that measure underflows for certain: no gauge there.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double w = pb.width(), h = pb.height();
  const double corners[4][2] = {{1.0, 1.0}, {w, 1.0}, {1.0, h}, {w, h}};  // padded
  double top = -kInf;                            // max over the goals of -ln g (shift 0)
  double nearest[4] = {kInf, kInf, kInf, kInf};  // per corner: the nearest goal's drift decay
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      if (pb.nodes(x, y) != Node::Goal) continue;
      const double px = x + 1.0, py = y + 1.0;
      top = std::max(top, -g.logAt(px, py));
      for (int k = 0; k < 4; ++k) {
        nearest[k] = std::min(nearest[k], std::abs(g.ax) * std::abs(corners[k][0] - px) +
                                              std::abs(g.ay) * std::abs(corners[k][1] - py));
      }
    }
  }
  if (top == -kInf) return std::nullopt;    // no goal (Problem::validate rejects it)
  constexpr double kUnderflowLogU = 700.0;  // below ln u = 0: double's normal range ends at -708
  if (*std::max_element(nearest, nearest + 4) > kRangeShift + kUnderflowLogU) return std::nullopt;
  g.shift = top - kRangeShift;
  return g;
}

Stencil fineStencil(const Problem& pb, const Gauge* gauge) {
  const Stencil s = stencilFor(pb.epsilon, pb.direction);
  if (gauge == nullptr || !gauge->drift()) return s;
  const double lr = std::sqrt(s.left * s.right), ud = std::sqrt(s.up * s.down);
  return {lr, lr, ud, ud};
}

void makeFineLevel(const Problem& pb, QLevel& L, const Gauge* gauge) {
  allocateLevel(L, pb.width(), pb.height(), false);  // f = 0: none stored
  std::vector<Stencil> stencils;
  if (!pb.uniform()) stencils.assign(L.padded(), stencilFor(pb.epsilon, pb.direction));
  // Problem::stencil's absorption factors, one per cost value, rather than a cosh per cell.
  std::array<double, kMaxCost + 1> absorption{};
  if (pb.weighted()) {
    for (int c = 0; c <= kMaxCost; ++c)
      absorption[c] = absorptionFactor(pb.cost_weight * c / 252.0);
  }
  for (int y = 0; y < pb.height(); ++y) {
    for (int x = 0; x < pb.width(); ++x) {
      const std::size_t i = L.at(x + 1, y + 1);
      L.node[i] = pb.nodes(x, y);
      if (pb.uniform() || pb.nodes(x, y) != Node::Free) continue;
      const Stencil s = stencilFor(
          pb.epsilon, pb.direction_field.empty() ? pb.direction : pb.direction_field(x, y));
      stencils[i] = pb.weighted() ? scaled(s, absorption[pb.costs(x, y)]) : s;
    }
  }
  finishLevel(L, pb.epsilon, pb.direction, stencils);
  L.gauge = {};
  // A drift gauge needs one stencil for every cell; a shift alone does not.
  if (gauge == nullptr || !gauge->active() || (gauge->drift() && !L.uniform)) return;
  L.gauge = *gauge;
  if (L.uniform) L.s = fineStencil(pb, gauge);
  const auto stride = static_cast<std::size_t>(L.stride);
  for (std::size_t i : L.goals) {
    L.u[i] =
        std::exp(-L.gauge.logAt(static_cast<double>(i % stride), static_cast<double>(i / stride)));
  }
}

bool logQAtLeast(const Field& field, double floor) {
  for (const double l : field.log_q.values()) {
    if (std::isfinite(l) && l < floor) return false;
  }
  return true;
}

QLevel makeFineLevel(const Problem& pb) {
  QLevel L;
  makeFineLevel(pb, L);
  return L;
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
      raiseWorst(worst, rel);
    }
  }
  return worst;
}

}  // namespace

double maxRelativeResidual(const QLevel& L, const RelativeResidual& rr) {
  // The free 4-neighbours of a reachable node are reachable, and its other neighbours hold
  // 0 or 1; so without negative q at reachable nodes and without q below kNormalQ, the cycle
  // norm's sums (relativeResidual, a vector of nodes at a time, 6x faster) are these exactly.
  if (rr.negative == 0 && rr.min_q >= kNormalQ) return rr.max;
  return L.uniform ? maxRelativeResidualImpl<true>(L) : maxRelativeResidualImpl<false>(L);
}

double maxRelativeResidual(const QLevel& L) {
  return maxRelativeResidual(L, relativeResidual(L));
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
