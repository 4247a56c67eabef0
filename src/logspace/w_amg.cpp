#include "logspace/w_amg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>

namespace hbvp::detail {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kCoarsestDense = 128;  // dense LU up to this many unknowns
constexpr int kMaxLevels = 40;
// Piecewise-constant prolongation under-corrects smooth errors (the aggregated operator is
// too weak); scaling the coarse correction is the usual remedy. Measured on umass: Krylov
// iterations per band 28 -> 15 with 1.5, 18 with 2.0.
constexpr double kOverCorrection = 1.5;

// Sparsity of a level as seen by the aggregation: rows, columns and the id of each nonzero in
// the level's own entry numbering (used to map values to the coarse level).
struct Pattern {
  std::size_t n = 0;
  std::vector<std::uint32_t> rowptr, col, eid;
  const std::vector<int>* bx = nullptr;
  const std::vector<int>* by = nullptr;
};

}  // namespace

struct WAmg::Scratch {
  std::vector<std::uint32_t> stack, start, members, fillpos, marker, pos;
  Pattern pattern;
};

namespace {

// Builds the coarse level of `p`: aggregates, pattern, entry map (sized `entries`).

void buildCoarse(const Pattern& p, std::size_t entries, std::vector<std::uint32_t>& agg,
                 std::vector<std::uint32_t>& rowptr, std::vector<std::uint32_t>& col,
                 std::vector<std::uint32_t>& entry_map, std::vector<int>& bx, std::vector<int>& by,
                 WAmg::Scratch& sc) {
  const std::vector<int>& fx = *p.bx;
  const std::vector<int>& fy = *p.by;
  agg.assign(p.n, kNone);
  bx.clear();
  by.clear();
  std::vector<std::uint32_t>& stack = sc.stack;
  stack.clear();
  std::uint32_t nc = 0;
  for (std::size_t i = 0; i < p.n; ++i) {
    if (agg[i] != kNone) continue;
    const int kx = fx[i] >> 1, ky = fy[i] >> 1;
    agg[i] = nc;
    stack.push_back(static_cast<std::uint32_t>(i));
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      for (std::uint32_t e = p.rowptr[u]; e < p.rowptr[u + 1]; ++e) {
        const std::uint32_t v = p.col[e];
        if (agg[v] != kNone || (fx[v] >> 1) != kx || (fy[v] >> 1) != ky) continue;
        agg[v] = nc;
        stack.push_back(v);
      }
    }
    bx.push_back(kx);
    by.push_back(ky);
    ++nc;
  }
  // Members of each aggregate (counting sort).
  std::vector<std::uint32_t>& start = sc.start;
  std::vector<std::uint32_t>& members = sc.members;
  std::vector<std::uint32_t>& fillpos = sc.fillpos;
  start.assign(nc + 1, 0);
  members.resize(p.n);
  for (std::size_t i = 0; i < p.n; ++i) ++start[agg[i] + 1];
  for (std::uint32_t c = 0; c < nc; ++c) start[c + 1] += start[c];
  fillpos.assign(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < p.n; ++i) members[fillpos[agg[i]]++] = static_cast<std::uint32_t>(i);
  entry_map.assign(entries, kNone);
  rowptr.assign(1, 0);
  col.clear();
  std::vector<std::uint32_t>& marker = sc.marker;
  std::vector<std::uint32_t>& pos = sc.pos;
  marker.assign(nc, kNone);
  pos.assign(nc, 0);
  for (std::uint32_t c = 0; c < nc; ++c) {
    for (std::uint32_t m = start[c]; m < start[c + 1]; ++m) {
      const std::uint32_t i = members[m];
      for (std::uint32_t e = p.rowptr[i]; e < p.rowptr[i + 1]; ++e) {
        const std::uint32_t cj = agg[p.col[e]];
        if (marker[cj] != c) {
          marker[cj] = c;
          pos[cj] = static_cast<std::uint32_t>(col.size());
          col.push_back(cj);
        }
        entry_map[p.eid[e]] = pos[cj];
      }
    }
    rowptr.push_back(static_cast<std::uint32_t>(col.size()));
  }
}

}  // namespace

WAmg::WAmg(const WSystem& fine, int padded_width) : fine_(fine) {
  build(padded_width);
}

WAmg::~WAmg() = default;

bool WAmg::build(int padded_width, const std::function<bool()>& stop) {
  const WSystem& fine = fine_;
  const std::size_t n0 = fine.n;
  count_ = 0;
  res0_.assign(n0 + 1, 0.0);
  tmp_.assign(n0 + 1, 0.0);
  if (!scratch_) scratch_ = std::make_unique<Scratch>();
  levels_.reserve(kMaxLevels);  // never reallocates: the pattern points into levels
  // Level-0 pattern: entry 5j is the diagonal, 5j + 1 + k the neighbour in direction k.
  std::vector<int>& fx = fx_;
  std::vector<int>& fy = fy_;
  fx.resize(n0);
  fy.resize(n0);
  Pattern& p = scratch_->pattern;
  p.n = n0;
  p.rowptr.assign(1, 0);
  p.col.clear();
  p.eid.clear();
  for (std::size_t j = 0; j < n0; ++j) {
    fx[j] = static_cast<int>(fine.cell[j] % static_cast<std::uint32_t>(padded_width));
    fy[j] = static_cast<int>(fine.cell[j] / static_cast<std::uint32_t>(padded_width));
    p.col.push_back(static_cast<std::uint32_t>(j));
    p.eid.push_back(static_cast<std::uint32_t>(5 * j));
    for (int k = 0; k < 4; ++k) {
      if (fine.nb[k][j] == n0) continue;
      p.col.push_back(fine.nb[k][j]);
      p.eid.push_back(static_cast<std::uint32_t>(5 * j + 1 + static_cast<std::size_t>(k)));
    }
    p.rowptr.push_back(static_cast<std::uint32_t>(p.col.size()));
  }
  p.bx = &fx;
  p.by = &fy;
  std::size_t entries = 5 * n0;
  std::size_t nf = n0;
  while (nf > kCoarsestDense && static_cast<int>(count_) < kMaxLevels) {
    if (stop && stop()) return false;
    if (levels_.size() <= count_) levels_.emplace_back();
    Level& lv = levels_[count_];
    buildCoarse(p, entries, lv.agg, lv.rowptr, lv.col, lv.entry_map, lv.bx, lv.by, *scratch_);
    lv.n = lv.bx.size();
    lv.val.assign(lv.col.size(), 0.0);
    lv.diag.assign(lv.n, 0.0);
    lv.x.assign(lv.n, 0.0);
    lv.b.assign(lv.n, 0.0);
    lv.r.assign(lv.n, 0.0);
    const bool stalled = lv.n * 10 > nf * 9;
    ++count_;
    const Level& c = lv;
    nf = c.n;
    if (stalled) break;
    p.n = c.n;
    p.rowptr = c.rowptr;
    p.col = c.col;
    p.eid.resize(c.col.size());
    for (std::size_t e = 0; e < c.col.size(); ++e) p.eid[e] = static_cast<std::uint32_t>(e);
    p.bx = &c.bx;
    p.by = &c.by;
    entries = c.col.size();
  }
  return true;
}

void WAmg::reserve(std::size_t size) {
  if (!scratch_) scratch_ = std::make_unique<Scratch>();
  Scratch& sc = *scratch_;
  for (auto* v : {&res0_, &tmp_}) v->reserve(size);
  fx_.reserve(size);
  fy_.reserve(size);
  sc.pattern.rowptr.reserve(size + 1);
  sc.pattern.col.reserve(5 * size);
  sc.pattern.eid.reserve(5 * size);
  for (auto* v : {&sc.stack, &sc.start, &sc.members, &sc.fillpos, &sc.marker, &sc.pos}) {
    v->reserve(size + 1);
  }
  // An estimate (the vectors grow if it is short): aggregates at least halve the unknowns on
  // corridors and quarter them in open areas; a coarse row has at most 9 entries.
  levels_.reserve(kMaxLevels);
  std::size_t nf = size, entries_f = 5 * size;
  for (int li = 0; li < kMaxLevels && nf > kCoarsestDense; ++li) {
    if (levels_.size() <= static_cast<std::size_t>(li)) levels_.emplace_back();
    Level& lv = levels_[static_cast<std::size_t>(li)];
    const std::size_t nc = nf / 2 + 1;
    lv.agg.reserve(nf);
    lv.entry_map.reserve(entries_f);
    lv.rowptr.reserve(nc + 1);
    lv.col.reserve(9 * nc);
    lv.val.reserve(9 * nc);
    for (auto* v : {&lv.bx, &lv.by}) v->reserve(nc);
    for (auto* v : {&lv.diag, &lv.x, &lv.b, &lv.r}) v->reserve(nc);
    nf = nc;
    entries_f = 9 * nc;
  }
}

std::size_t WAmg::unknowns(int level) const {
  return level == 0 ? fine_.n : levels_[static_cast<std::size_t>(level - 1)].n;
}

void WAmg::update() {
  if (count_ == 0) return;
  Level& l1 = levels_[0];
  std::fill(l1.val.begin(), l1.val.end(), 0.0);
  for (std::size_t j = 0; j < fine_.n; ++j) {
    l1.val[l1.entry_map[5 * j]] += 1.0;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t e = l1.entry_map[5 * j + 1 + static_cast<std::size_t>(k)];
      if (e != kNone) l1.val[e] -= fine_.b[k][j];
    }
  }
  for (std::size_t li = 1; li < count_; ++li) {
    const Level& f = levels_[li - 1];
    Level& c = levels_[li];
    std::fill(c.val.begin(), c.val.end(), 0.0);
    for (std::size_t e = 0; e < f.val.size(); ++e) c.val[c.entry_map[e]] += f.val[e];
  }
  // Far from the solution the rows of I - B do not sum to >= 0 (r > 0), and summing them over
  // an aggregate can make a coarse diagonal vanish. Lumping keeps every coarse operator weakly
  // diagonally dominant (an M-matrix); near the solution the change vanishes with r.
  for (std::size_t li = 0; li < count_; ++li) {
    Level& lv = levels_[li];
    for (std::size_t i = 0; i < lv.n; ++i) {
      double off = 0.0;
      std::uint32_t dpos = lv.rowptr[i];
      for (std::uint32_t e = lv.rowptr[i]; e < lv.rowptr[i + 1]; ++e) {
        if (lv.col[e] == i) {
          dpos = e;
        } else {
          off += std::abs(lv.val[e]);
        }
      }
      lv.val[dpos] = std::max(lv.val[dpos], off);
      lv.diag[i] = lv.val[dpos];
    }
  }
  factorCoarsest();
}

void WAmg::factorCoarsest() {
  const Level& lv = levels_[count_ - 1];
  if (lv.n > kCoarsestDense) return;
  const std::size_t m = lv.n;
  lu_.assign(m * m, 0.0);
  piv_.assign(m, 0);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::uint32_t e = lv.rowptr[i]; e < lv.rowptr[i + 1]; ++e)
      lu_[i * m + lv.col[e]] = lv.val[e];
  }
  for (std::size_t k = 0; k < m; ++k) {
    std::size_t best = k;
    for (std::size_t i = k + 1; i < m; ++i) {
      if (std::abs(lu_[i * m + k]) > std::abs(lu_[best * m + k])) best = i;
    }
    piv_[k] = best;
    if (best != k) {
      for (std::size_t c = 0; c < m; ++c) std::swap(lu_[k * m + c], lu_[best * m + c]);
    }
    const double pk = lu_[k * m + k];
    if (pk == 0.0) continue;
    for (std::size_t i = k + 1; i < m; ++i) {
      const double f = lu_[i * m + k] / pk;
      lu_[i * m + k] = f;
      if (f == 0.0) continue;
      for (std::size_t c = k + 1; c < m; ++c) lu_[i * m + c] -= f * lu_[k * m + c];
    }
  }
}

void WAmg::solveCoarsest(Level& lv) {
  const std::size_t m = lv.n;
  if (m > kCoarsestDense) {  // aggregation stalled: plain smoothing
    std::fill(lv.x.begin(), lv.x.end(), 0.0);
    for (int s = 0; s < 10; ++s) {
      smooth(lv, true);
      smooth(lv, false);
    }
    return;
  }
  std::vector<double>& x = lv.x;
  x = lv.b;
  for (std::size_t k = 0; k < m; ++k) std::swap(x[k], x[piv_[k]]);
  for (std::size_t i = 0; i < m; ++i) {
    double s = x[i];
    for (std::size_t c = 0; c < i; ++c) s -= lu_[i * m + c] * x[c];
    x[i] = s;
  }
  for (std::size_t i = m; i-- > 0;) {
    double s = x[i];
    for (std::size_t c = i + 1; c < m; ++c) s -= lu_[i * m + c] * x[c];
    const double d = lu_[i * m + i];
    x[i] = d != 0.0 ? s / d : 0.0;
  }
}

void WAmg::smooth(Level& lv, bool forward) {
  for (std::size_t t = 0; t < lv.n; ++t) {
    const std::size_t i = forward ? t : lv.n - 1 - t;
    double s = lv.b[i];
    for (std::uint32_t e = lv.rowptr[i]; e < lv.rowptr[i + 1]; ++e)
      s -= lv.val[e] * lv.x[lv.col[e]];
    if (lv.diag[i] != 0.0) lv.x[i] += s / lv.diag[i];
  }
}

void WAmg::cycle(std::size_t li) {
  Level& lv = levels_[li];
  if (li + 1 == count_) {
    solveCoarsest(lv);
    return;
  }
  std::fill(lv.x.begin(), lv.x.end(), 0.0);
  smooth(lv, true);
  // r = b - A x, restricted (summed over each aggregate) to the next level.
  Level& nx = levels_[li + 1];
  std::fill(nx.b.begin(), nx.b.end(), 0.0);
  for (std::size_t i = 0; i < lv.n; ++i) {
    double s = lv.b[i];
    for (std::uint32_t e = lv.rowptr[i]; e < lv.rowptr[i + 1]; ++e)
      s -= lv.val[e] * lv.x[lv.col[e]];
    nx.b[nx.agg[i]] += s;
  }
  cycle(li + 1);
  for (std::size_t i = 0; i < lv.n; ++i) lv.x[i] += kOverCorrection * nx.x[nx.agg[i]];
  smooth(lv, false);
}

void WAmg::apply(const std::vector<double>& v, std::vector<double>& z) {
  const std::size_t n = fine_.n;
  fine_.precondition(v, z);
  if (count_ == 0) return;
  fine_.multiply(z, res0_);
  Level& l1 = levels_[0];
  std::fill(l1.b.begin(), l1.b.end(), 0.0);
  for (std::size_t j = 0; j < n; ++j) l1.b[l1.agg[j]] += v[j] - res0_[j];
  cycle(0);
  for (std::size_t j = 0; j < n; ++j) z[j] += kOverCorrection * l1.x[l1.agg[j]];
  // Post-smoothing: z += DILU^-1 (v - A z).
  fine_.multiply(z, res0_);
  for (std::size_t j = 0; j < n; ++j) res0_[j] = v[j] - res0_[j];
  res0_[n] = 0.0;
  fine_.precondition(res0_, tmp_);
  for (std::size_t j = 0; j < n; ++j) z[j] += tmp_[j];
  z[n] = 0.0;
}

}  // namespace hbvp::detail
