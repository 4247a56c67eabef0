// Open coarse nodes of the Galerkin setup (galerkin.hpp, coarsenQLevel): a coarse node whose
// fine neighbourhood is all free takes the values of the centre of an all-free patch instead
// of its own products R A P, bit for bit the same.
#include <cstdint>
#include <vector>

#include "multigrid/galerkin.hpp"

namespace hbvp::detail {
namespace {

// Open coarse nodes. The values of coarse node C depend on the fine nodes within 6 of 2C:
// P(C) on the fine operator's rows 2C - 1 .. 2C + 3 (its pass-2 weights read C + 1), R on
// those of A^T, one node further out, and A_c(C) on P and R of C's neighbours. A node whose
// fine window of radius 6 is all free (no obstacle, goal or ghost) therefore takes the same
// values as a node in the middle of an all-free patch, bit for bit (the same code computes
// both). Galerkin.OpenShortcutIsExact checks this on maps with walls at every offset; it still
// passes with a radius of 3 (the 5-point fine operator has no corner couplings) and fails at 2.
constexpr int kOpenRadius = 6;

// `out` for the coarse level of a fw x fh fine level: a coarse node is open when every fine
// node within kOpenRadius of 2C (Chebyshev) is inside and free(x, y). Free runs per fine row,
// then per coarse column the fine rows whose window is free.
template <class Free>
void markOpen(int fw, int fh, Free free, std::vector<std::uint8_t>& out,
              std::vector<std::uint32_t>& rows) {
  constexpr int kSpan = 2 * kOpenRadius + 1;
  const int cw = fw / 2, ch = fh / 2;
  const std::ptrdiff_t cs = cw + 2;
  out.assign(static_cast<std::size_t>(cs) * static_cast<std::size_t>(ch + 2), 0);
  rows.assign(static_cast<std::size_t>(cw + 2), 0);
  for (int y = 1; y <= fh; ++y) {
    int run = 0;  // free nodes ending at x
    for (int x = 1; x <= fw; ++x) {
      run = free(x, y) ? run + 1 : 0;
      const int c = x - kOpenRadius;  // the window [c - R, c + R] ends here
      if (c < 2 || (c & 1) || c / 2 > cw) continue;
      std::uint32_t& n = rows[static_cast<std::size_t>(c / 2)];
      n = run >= kSpan ? n + 1 : 0;
    }
    const int r = y - kOpenRadius;  // the window of coarse row r / 2 ends here
    if (r < 2 || (r & 1) || r / 2 > ch) continue;
    std::uint8_t* row = out.data() + (r / 2) * cs;
    for (int I = 1; I <= cw; ++I) row[I] = rows[static_cast<std::size_t>(I)] >= kSpan;
  }
}

// The values of the centre node of G, the coarse level of a patch.
GalerkinScratch::OpenValues centreValues(const GalerkinLevel& G) {
  const std::size_t C = G.at(G.w / 2, G.h / 2);
  GalerkinScratch::OpenValues v;
  for (int k = 0; k < kTransfer; ++k) {
    v.p[static_cast<std::size_t>(k)] = GalerkinLevel::plane(G.p, G.padded(), k)[C];
    v.rt[static_cast<std::size_t>(k)] = GalerkinLevel::plane(G.rt, G.padded(), k)[C];
  }
  for (int k = 0; k < 9; ++k) v.a[static_cast<std::size_t>(k)] = G.coef(k, C);
  v.dinv = G.dinv[C];
  return v;
}

constexpr int kPatch = 4 * kOpenRadius + 16;  // fine nodes per side; the centre is 20 from ghosts

// The values of an open node of the first coarse level for stencil s: those of the centre of
// an all-free patch, computed by the same code as every other node.
GalerkinScratch::OpenValues openValues(const Stencil& s) {
  QLevel patch;
  patch.w = patch.h = kPatch;
  patch.stride = kPatch + 2;
  patch.uniform = true;
  patch.s = s;
  patch.mask.assign(patch.padded(), 0.0);
  for (int y = 1; y <= kPatch; ++y) {
    for (int x = 1; x <= kPatch; ++x) patch.mask[patch.at(x, y)] = 1.0;
  }
  GalerkinLevel G;
  GalerkinScratch scratch;
  coarsenQLevelNodes(patch, G, scratch, nullptr, nullptr, nullptr);
  return centreValues(G);
}

// The same one level further down: the centre of a patch whose every node is open.
GalerkinScratch::OpenValues openValuesBelow(const GalerkinScratch::OpenValues& above) {
  GalerkinLevel patch;
  patch.w = patch.h = kPatch;
  patch.stride = kPatch + 2;
  patch.a.assign(9 * patch.padded(), 0.0f);
  patch.dinv.assign(patch.padded(), 0.0);
  for (int y = 1; y <= kPatch; ++y) {
    for (int x = 1; x <= kPatch; ++x) {
      const std::size_t i = patch.at(x, y);
      for (int k = 0; k < 9; ++k) patch.coef(k, i) = above.a[static_cast<std::size_t>(k)];
      patch.dinv[i] = above.dinv;
    }
  }
  GalerkinLevel G;
  GalerkinScratch scratch;
  coarsenGalerkinNodes(patch, G, scratch, nullptr, nullptr, nullptr);
  return centreValues(G);
}

}  // namespace

void coarsenQLevel(const QLevel& L, GalerkinLevel& G, GalerkinScratch& scratch,
                   const CoarseBox* box, bool open_shortcut) {
  scratch.chain_level = -1;
  if (!open_shortcut || box != nullptr || !L.uniform) {
    coarsenQLevelNodes(L, G, scratch, box, nullptr, nullptr);
    return;
  }
  if (scratch.open_stencil != L.s || scratch.open_values.empty()) {
    scratch.open_values.assign(1, openValues(L.s));
    scratch.open_stencil = L.s;
  }
  const double* m = L.mask.data();
  auto free = [&L, m](int x, int y) { return m[L.at(x, y)] != 0.0; };
  markOpen(L.w, L.h, free, scratch.open, scratch.open_rows);
  coarsenQLevelNodes(L, G, scratch, nullptr, scratch.open.data(), scratch.open_values.data());
  scratch.chain_level = 0;
}

void coarsenGalerkin(const GalerkinLevel& L, GalerkinLevel& G, GalerkinScratch& scratch,
                     const CoarseBox* box) {
  const bool chained =
      box == nullptr && scratch.chain_level >= 0 && scratch.open.size() == L.padded();
  if (!chained) {
    scratch.chain_level = -1;
    coarsenGalerkinNodes(L, G, scratch, box, nullptr, nullptr);
    return;
  }
  const auto level = static_cast<std::size_t>(scratch.chain_level) + 1;
  if (scratch.open_values.size() <= level) {
    scratch.open_values.push_back(openValuesBelow(scratch.open_values[level - 1]));
  }
  const std::uint8_t* open = scratch.open.data();
  auto free = [&L, open](int x, int y) { return open[L.at(x, y)] != 0; };
  markOpen(L.w, L.h, free, scratch.open_next, scratch.open_rows);
  coarsenGalerkinNodes(L, G, scratch, nullptr, scratch.open_next.data(),
                       &scratch.open_values[level]);
  scratch.open.swap(scratch.open_next);
  scratch.chain_level = static_cast<int>(level);
}

GalerkinLevel coarsenQLevel(const QLevel& fine) {
  GalerkinLevel G;
  GalerkinScratch scratch;
  coarsenQLevel(fine, G, scratch, nullptr);
  return G;
}

GalerkinLevel coarsenGalerkin(const GalerkinLevel& fine) {
  GalerkinLevel G;
  GalerkinScratch scratch;
  coarsenGalerkin(fine, G, scratch, nullptr);
  return G;
}

}  // namespace hbvp::detail
