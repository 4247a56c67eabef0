#include "exact/log_layers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "exact/log_tree.hpp"
#include "kernels/level_memory.hpp"
#include "kernels/simd.hpp"
#include "logspace/log_common.hpp"
#include "logspace/log_residual.hpp"

namespace hbvp::detail {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint32_t kNoGroup = 0xffffffffu;
// A free square this wide has wavefronts longer than kMaxLayerGroup: checked first, so that
// open maps leave before the breadth-first pass.
constexpr int kOpenSquare = kMaxLayerGroup / 2 + 1;
// The factor pool holds sum m n doubles, the elimination costs about sum m^2 (m / 3 + n)
// multiply-adds; beyond these per reached cell the iterative paths are faster. Measured:
// large_maze and small_maze 17 doubles and 430-460 operations a cell, solved at about 260 ns
// a cell; AR0500SR needs 35 and 2260 (24 ms, where the q-space FMG takes 33 ms), the default's
// q-space path about 200-750 ns a cell on the open shared maps.
constexpr std::size_t kPoolPerCell = 40;
constexpr double kFlopsPerCell = 1000.0;
// And at most 1 GiB of factors in all (a maze like large_maze of 8 million cells).
constexpr std::size_t kPoolLimit = std::size_t{1} << 27;
// Within a group one scale serves every value; below this fraction of the group's largest the
// smaller ones would lose digits.
constexpr double kSmallestInGroup = 1e-250;

// A free square of kOpenSquare x kOpenSquare cells, found row by row from the top: open maps
// have one within their first rooms.
bool hasOpenSquare(const Problem& pb) {
  const int w = pb.width();
  std::vector<int> run(static_cast<std::size_t>(w), 0);  // free cells up to this row
  for (int y = 0; y < pb.height(); ++y) {
    int wide = 0;
    for (int x = 0; x < w; ++x) {
      int& r = run[static_cast<std::size_t>(x)];
      r = pb.nodes(x, y) == Node::Free ? r + 1 : 0;
      wide = r >= kOpenSquare ? wide + 1 : 0;
      if (wide >= kOpenSquare) return true;
    }
  }
  return false;
}

std::uint32_t findRoot(LevelArray<std::uint32_t>& link, std::uint32_t p) {
  while (link[p] != p) {
    link[p] = link[link[p]];  // path halving
    p = link[p];
  }
  return p;
}

// Breadth first from all goals at once: order holds the reached free cells by layer.
void layersFromGoals(const PaddedTree& T, LayerScratch& s) {
  T.copyNodes(s.nodes);
  s.slot.assign(T.size(), 0);
  s.order.clear();
  s.layer.clear();
  s.order.reserve(T.size());
  s.layer.reserve(T.size());
  auto reach = [&](std::uint32_t c, std::uint32_t d) {
    s.order.push_back(c);
    s.layer.push_back(d);
    s.slot[c] = static_cast<std::uint32_t>(s.order.size());
  };
  for (std::uint32_t g = 0; g < s.nodes.size(); ++g) {
    if (s.nodes[g] != Node::Goal) continue;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t r = T.next(g, k);
      if (s.nodes[r] == Node::Free && s.slot[r] == 0) reach(r, 1);
    }
  }
  for (std::size_t head = 0; head < s.order.size(); ++head) {
    const std::uint32_t c = s.order[head];
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t t = T.next(c, k);
      if (s.nodes[t] == Node::Free && s.slot[t] == 0) reach(t, s.layer[head] + 1);
    }
  }
}

// Groups from the outermost layer inwards: the layer-(d - 1) neighbours of each group of
// layer d are joined into one group. False when a group grows beyond kMaxLayerGroup.
bool groupLayers(const PaddedTree& T, LayerScratch& s) {
  const std::size_t n = s.order.size();
  s.link.resize(n);
  s.anchor.assign(n, kNone);
  s.place.assign(n, 1);  // group sizes at the roots, for now
  for (std::uint32_t p = 0; p < n; ++p) s.link[p] = p;
  // Unites two roots (by size); false when the group grows beyond kMaxLayerGroup.
  auto join = [&s](std::uint32_t a, std::uint32_t b) {
    if (a == b) return true;
    const auto [big, small] = s.place[a] >= s.place[b] ? std::pair{a, b} : std::pair{b, a};
    s.link[small] = big;
    s.place[big] += s.place[small];
    return s.place[big] <= static_cast<std::uint32_t>(kMaxLayerGroup);
  };
  // Layers are contiguous in `order`; walk them from the last. Layer d holds the positions
  // [begin, end), layer d - 1 [lower, begin): a neighbour's layer is a range test on its
  // position (slot - 1; slot 0 wraps to a position past every range).
  auto layerStart = [&s](std::size_t end) {
    const std::uint32_t d = s.layer[end - 1];
    while (end > 0 && s.layer[end - 1] == d) --end;
    return end;
  };
  std::size_t end = n, begin = n > 0 ? layerStart(n) : 0;
  while (end > 0) {
    const std::uint32_t d = s.layer[end - 1];
    const std::size_t lower = d >= 2 ? layerStart(begin) : begin;
    // Goals of both parities (two goal cells side by side) leave neighbours within a layer;
    // they share a group.
    for (std::size_t p = begin; p < end; ++p) {
      for (int k = 0; k < 4; ++k) {
        const std::uint32_t q = s.slot[T.next(s.order[p], k)] - 1;
        if (q < begin || q >= end) continue;
        if (!join(findRoot(s.link, static_cast<std::uint32_t>(p)), findRoot(s.link, q))) {
          return false;
        }
      }
    }
    if (d >= 2) {
      for (std::size_t p = begin; p < end; ++p) {
        const std::uint32_t root = findRoot(s.link, static_cast<std::uint32_t>(p));
        for (int k = 0; k < 4; ++k) {
          const std::uint32_t q = s.slot[T.next(s.order[p], k)] - 1;
          if (q < lower || q >= begin) continue;
          const std::uint32_t t = findRoot(s.link, q);
          if (s.anchor[root] == kNone) {
            s.anchor[root] = t;
            continue;
          }
          if (!join(findRoot(s.link, s.anchor[root]), t)) return false;
        }
      }
    }
    end = begin;
    begin = lower;
  }
  return true;
}

// Group ids in breadth-first order (so by layer), members listed group by group, each group's
// parent group and the offsets of its factor X. False when the pool or the elimination would
// be too large.
bool collectGroups(LayerScratch& s) {
  const std::size_t n = s.order.size();
  for (std::uint32_t p = 0; p < n; ++p) s.link[p] = findRoot(s.link, p);  // link: the root
  LevelArray<std::uint32_t>& id = s.id;                                   // per root: its group id
  id.assign(n, kNone);
  std::uint32_t groups = 0;
  s.group_at.assign(1, 0);
  for (std::uint32_t p = 0; p < n; ++p) {
    std::uint32_t& g = id[s.link[p]];
    if (g == kNone) {
      g = groups++;
      s.group_at.push_back(0);
    }
    ++s.group_at[g + 1];
  }
  for (std::uint32_t g = 0; g < groups; ++g) s.group_at[g + 1] += s.group_at[g];
  s.members.resize(n);
  LevelArray<std::uint32_t>& fill = s.parent;  // per group: the next free member slot
  fill.assign(s.group_at.begin(), s.group_at.end() - 1);
  for (std::uint32_t p = 0; p < n; ++p) {
    const std::uint32_t g = id[s.link[p]];
    s.place[p] = fill[g] - s.group_at[g];
    s.members[fill[g]++] = p;
  }
  s.parent.assign(groups, kNoGroup);
  s.x_at.assign(groups + 1, 0);
  for (std::uint32_t g = 0; g < groups; ++g) {
    // The parent group is that of the root's anchor (any layer-(d - 1) neighbour).
    const std::uint32_t a = s.anchor[s.link[s.members[s.group_at[g]]]];
    if (a != kNone) s.parent[g] = id[s.link[a]];
    const std::size_t m = s.group_at[g + 1] - s.group_at[g];
    const std::size_t pn =
        s.parent[g] == kNoGroup ? 1 : s.group_at[s.parent[g] + 1] - s.group_at[s.parent[g]];
    s.x_at[g + 1] = s.x_at[g] + m * pn;
  }
  for (std::uint32_t p = 0; p < n; ++p) s.link[p] = id[s.link[p]];  // link: the group id now
  double flops = 0.0;
  for (std::uint32_t g = 0; g < groups; ++g) {
    const double m = s.group_at[g + 1] - s.group_at[g];
    const double pn = static_cast<double>(s.x_at[g + 1] - s.x_at[g]) / m;
    flops += m * m * (m / 3.0 + pn);
  }
  return s.x_at[groups] <= std::min(kPoolPerCell * n, kPoolLimit) &&
         flops <= kFlopsPerCell * static_cast<double>(n);
}

// Gaussian elimination without pivoting (M is row diagonally dominant, an M-matrix) of the
// m rows of M (sm doubles apart), applied to B (sb apart) alongside. A row update starts at
// the vector holding column k + 1: the few columns left of it are below the diagonal, and
// nothing reads them again. False at a pivot that is not positive.
template <class V>
[[gnu::always_inline]] inline bool factorRows(double* M, double* B, std::size_t m, std::size_t sm,
                                              std::size_t sb) {
  constexpr std::size_t kLanes = simd::kLanesIn<V>;
  auto axpy = [](double* y, double f, const double* x, std::size_t from, std::size_t to)
      __attribute__((always_inline)) {
    for (std::size_t j = from; j < to; j += kLanes) {
      simd::store(y + j, simd::load<V>(y + j) - simd::splat<V>(f) * simd::load<V>(x + j));
    }
  };
  for (std::size_t k = 0; k < m; ++k) {
    const double pivot = M[k * sm + k];
    if (!(pivot > 0.0)) return false;
    const double inverse = 1.0 / pivot;
    const std::size_t from = (k + 1) / kLanes * kLanes;
    for (std::size_t i = k + 1; i < m; ++i) {
      const double f = M[i * sm + k] * inverse;
      if (f == 0.0) continue;
      axpy(&M[i * sm], f, &M[k * sm], from, sm);
      axpy(&B[i * sb], f, &B[k * sb], 0, sb);
    }
  }
  return true;
}
// The same for rows of kM and kB vectors: the pivot row stays in registers while the rows
// below it are updated (the generic loop reloads it for every row, as it cannot tell the rows
// apart), and the row loops are unrolled. The same operations in the same order, so the same
// bits. Measured on epic/large_maze (groups of 14 cells in corridors, 15-54 at junctions,
// which take two thirds of the work), whole-vector child rows and these together: the
// elimination 88 -> 76 ms (medians of 12 solves in kept scratch, 2026-12-17).
template <class V, int kM, int kB>
[[gnu::always_inline]] inline bool factorRows(double* M, double* B, std::size_t m) {
  constexpr std::size_t kLanes = simd::kLanesIn<V>;
  constexpr std::size_t sm = kM * kLanes, sb = kB * kLanes;
  for (std::size_t k = 0; k < m; ++k) {
    const double pivot = M[k * sm + k];
    if (!(pivot > 0.0)) return false;
    const double inverse = 1.0 / pivot;
    const int from = static_cast<int>((k + 1) / kLanes);
    V mk[kM], bk[kB];
    for (int v = 0; v < kM; ++v) mk[v] = simd::load<V>(M + k * sm + v * kLanes);
    for (int v = 0; v < kB; ++v) bk[v] = simd::load<V>(B + k * sb + v * kLanes);
    for (std::size_t i = k + 1; i < m; ++i) {
      const double f = M[i * sm + k] * inverse;
      if (f == 0.0) continue;
      const V fv = simd::splat<V>(f);
      for (int v = from; v < kM; ++v) {
        double* y = M + i * sm + v * kLanes;
        simd::store(y, simd::load<V>(y) - fv * mk[v]);
      }
      for (int v = 0; v < kB; ++v) {
        double* y = B + i * sb + v * kLanes;
        simd::store(y, simd::load<V>(y) - fv * bk[v]);
      }
    }
  }
  return true;
}

// factorRows<kM, kB> for rows of up to kMaxRowVectors vectors (groups of up to 40 cells and
// parents of as many), the generic loop beyond.
inline constexpr int kMaxRowVectors = 5;
template <class V, int kM, int kB>
[[gnu::always_inline]] inline bool factorAny(double* M, double* B, std::size_t m, std::size_t sm,
                                             std::size_t sb) {
  constexpr std::size_t kLanes = simd::kLanesIn<V>;
  if constexpr (kM > kMaxRowVectors) {
    return factorRows<V>(M, B, m, sm, sb);
  } else if constexpr (kB > kMaxRowVectors) {
    return factorAny<V, kM + 1, 1>(M, B, m, sm, sb);
  } else {
    if (sm == kM * kLanes && sb == kB * kLanes) return factorRows<V, kM, kB>(M, B, m);
    return factorAny<V, kM, kB + 1>(M, B, m, sm, sb);
  }
}

// X_g = M^-1 B for every group, the outermost first: M = I - sum over the children of
// A_(g, child) X_child, B = A_(g, parent) (the goals' weight for layer 1). False if a pivot
// is not positive (cannot happen for eps < 2: M is an M-matrix), or past the time limit.
template <class V>
[[gnu::always_inline]] inline bool eliminateLanes(const PaddedTree& T, LayerScratch& s,
                                                  const Stopwatch& clock,
                                                  const SolverOptions& options) {
  constexpr std::size_t kLanes = simd::kLanesIn<V>;
  const std::size_t groups = s.parent.size();
  s.x.resize(s.x_at[groups] + kLanes);
  std::fill_n(s.x.end() - kLanes, kLanes, 0.0);  // the slack whole-vector reads reach
  // Scratch rows padded to whole vectors (zeros beyond the last column), so that the row
  // operations below run on whole vectors: at m of about 14 the scalar tails of plain loops
  // took most of the time.
  auto whole = [](std::size_t k) { return (k + kLanes - 1) / kLanes * kLanes; };
  const std::size_t cap = whole(kMaxLayerGroup);
  std::vector<double> M(kMaxLayerGroup * cap), B(kMaxLayerGroup * cap), X(kMaxLayerGroup * cap);
  for (std::size_t g = groups; g-- > 0;) {
    if (g % 1024 == 0 && options.stopRequested(1e-3 * clock.ms())) return false;
    const std::uint32_t* cells = s.members.data() + s.group_at[g];
    const std::size_t m = s.group_at[g + 1] - s.group_at[g];
    const std::size_t pn = (s.x_at[g + 1] - s.x_at[g]) / m;
    const std::size_t sm = whole(m), sb = whole(pn);
    std::fill_n(M.begin(), m * sm, 0.0);
    std::fill_n(B.begin(), m * sb, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      double* mi = &M[i * sm];
      double* bi = &B[i * sb];
      mi[i] = 1.0;
      const std::uint32_t c = s.order[cells[i]];
      const std::uint32_t d = s.layer[cells[i]];
      const std::array<double, 4> a = T.weights(c);
      for (int k = 0; k < 4; ++k) {
        const std::uint32_t t = T.next(c, k);
        if (s.nodes[t] == Node::Goal) {
          bi[0] += a[k];  // layer 1: the goals, q = 1
          continue;
        }
        const std::uint32_t slot = s.slot[t];
        if (slot == 0) continue;  // obstacle (or not reached: cannot neighbour a reached cell)
        const std::uint32_t q = slot - 1;
        if (s.layer[q] + 1 == d) {
          bi[s.place[q]] += a[k];
        } else if (s.layer[q] == d) {  // same group (groupLayers)
          mi[s.place[q]] -= a[k];
        } else {  // layer d + 1: a child group, whose X maps this group's values to its own
          const std::uint32_t child = s.link[q];
          // Whole vectors: the lanes past column m read the next row of the pool (or its
          // zeroed slack) into M's padding, which nothing reads.
          const double* xr = s.x.data() + s.x_at[child] + s.place[q] * m;
          const V f = simd::splat<V>(a[k]);
          for (std::size_t j = 0; j < sm; j += kLanes) {
            simd::store(mi + j, simd::load<V>(mi + j) - f * simd::load<V>(xr + j));
          }
        }
      }
    }
    if (!factorAny<V, 1, 1>(M.data(), B.data(), m, sm, sb)) return false;
    // Back substitution, a row of X at a time, two vectors of it at a time in registers
    // (through memory, each update of the row waited for the last one's store).
    for (std::size_t i = m; i-- > 0;) {
      double* xi = &X[i * sb];
      const double* mi = &M[i * sm];
      const V d = simd::splat<V>(mi[i]);
      for (std::size_t j = 0; j < sb; j += 2 * kLanes) {
        const bool two = j + kLanes < sb;
        V a0 = simd::load<V>(&B[i * sb + j]);
        V a1 = two ? simd::load<V>(&B[i * sb + j + kLanes]) : V{};
        for (std::size_t k = i + 1; k < m; ++k) {
          const V f = simd::splat<V>(mi[k]);
          a0 -= f * simd::load<V>(&X[k * sb + j]);
          if (two) a1 -= f * simd::load<V>(&X[k * sb + j + kLanes]);
        }
        a0 /= d;
        simd::store(xi + j, a0 > 0.0 ? a0 : V{});  // probabilities, to rounding
        if (two) {
          a1 /= d;
          simd::store(xi + j + kLanes, a1 > 0.0 ? a1 : V{});
        }
      }
      std::copy_n(xi, pn, s.x.data() + s.x_at[g] + i * pn);
    }
  }
  return true;
}

// q = e^scale v group by group from the goals, v = X v_parent / max. False where a value
// falls below kSmallestInGroup of its group's largest (or is not positive).
bool substitute(LayerScratch& s) {
  const std::size_t groups = s.parent.size();
  s.v.resize(s.members.size());
  s.scale.resize(groups);
  const double one = 1.0;  // v of the goals, the parent of layer 1's groups
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t first = s.group_at[g];
    const std::size_t m = s.group_at[g + 1] - first;
    const std::size_t pn = (s.x_at[g + 1] - s.x_at[g]) / m;
    const double* x = s.x.data() + s.x_at[g];
    const std::uint32_t p = s.parent[g];
    const double* vp = p == kNoGroup ? &one : s.v.data() + s.group_at[p];
    double* v = s.v.data() + first;
    // Four rows at a time: each row's sum in column order, as one row alone, but four
    // independent chains of additions instead of one.
    std::size_t i = 0;
    for (; i + 4 <= m; i += 4) {
      const double* x0 = x + i * pn;
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (std::size_t j = 0; j < pn; ++j) {
        s0 += x0[j] * vp[j];
        s1 += x0[pn + j] * vp[j];
        s2 += x0[2 * pn + j] * vp[j];
        s3 += x0[3 * pn + j] * vp[j];
      }
      v[i] = s0;
      v[i + 1] = s1;
      v[i + 2] = s2;
      v[i + 3] = s3;
    }
    for (; i < m; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < pn; ++j) sum += x[i * pn + j] * vp[j];
      v[i] = sum;
    }
    double largest = 0.0;
    for (i = 0; i < m; ++i) largest = std::max(largest, v[i]);
    if (!(largest > 0.0)) return false;
    for (i = 0; i < m; ++i) {
      v[i] /= largest;
      if (!(v[i] >= kSmallestInGroup)) return false;
    }
    s.scale[g] = (p == kNoGroup ? 0.0 : s.scale[p]) + std::log(largest);
  }
  return true;
}

// ln v in place, a vector of members at a time (std::log per cell took 7 ms on large_maze).
template <class V>
[[gnu::always_inline]] inline void logOfVLanes(LayerScratch& s) {
  constexpr std::size_t kLanes = simd::kLanesIn<V>;
  const std::size_t members = s.v.size();
  std::size_t i = 0;
  for (; i + kLanes <= members; i += kLanes) {
    simd::store(s.v.data() + i, simd::log(simd::load<V>(s.v.data() + i)));  // v in (0, 1]
  }
  for (; i < members; ++i) s.v[i] = std::log(s.v[i]);
}

HBVP_SIMD_KERNEL(bool, eliminate,
                 (const PaddedTree& T, LayerScratch& s, const Stopwatch& clock,
                  const SolverOptions& options),
                 (T, s, clock, options))
HBVP_SIMD_KERNEL(void, logOfV, (LayerScratch & s), (s))

}  // namespace

std::optional<Solution> solveLogLayers(const Problem& problem, const SolverOptions& options,
                                       LayerScratch& s) {
  const Stopwatch clock;
  if (hasOpenSquare(problem)) return std::nullopt;
  const PaddedTree T(problem);
  layersFromGoals(T, s);
  if (s.order.empty() || !groupLayers(T, s) || !collectGroups(s) ||
      !eliminate(T, s, clock, options) || !substitute(s)) {
    return std::nullopt;
  }
  logOfV(s);
  // ln q = scale + ln v of each reached cell, straight into the field (q <= 1).
  const int w = problem.width(), h = problem.height();
  Solution sol{Field{outputGrid(w, h, kNegInf)}, {}};
  for (int y = 0; y < h; ++y) {
    const std::uint32_t row = T.at(0, y);
    double* out = &sol.field.log_q(0, y);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t slot = s.slot[row + x];
      if (s.nodes[row + x] == Node::Goal) {
        out[x] = 0.0;
      } else if (slot != 0) {
        const std::uint32_t p = slot - 1, g = s.link[p];
        out[x] = std::min(s.scale[g] + s.v[s.group_at[g] + s.place[p]], 0.0);
      }
    }
  }
  const double worst = logRelativeResidual(problem, sol.field.log_q);
  std::size_t largest = 0;
  for (std::size_t g = 0; g + 1 < s.group_at.size(); ++g) {
    largest = std::max<std::size_t>(largest, s.group_at[g + 1] - s.group_at[g]);
  }
  if (!exactReport(sol.report, SolvePath::ExactLayers, options, worst, clock.ms(), w, h,
                   "solved exactly by elimination along the " +
                       std::to_string(s.layer.empty() ? 0 : s.layer.back()) +
                       " breadth-first layers from the goals (" + std::to_string(s.parent.size()) +
                       " groups of at most " + std::to_string(largest) + " cells), in log space")) {
    return std::nullopt;
  }
  return sol;
}

}  // namespace hbvp::detail
