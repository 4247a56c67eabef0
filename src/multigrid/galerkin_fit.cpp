// Interpolation fitted to the field (GalerkinHierarchy::fitTo): the default solver's q-space
// attempt rebuilds its coarse levels once, from a field already right to a relative residual
// of 0.1, with each fine node's row of P scaled so that P reproduces that field there.
//
// Why: q falls exponentially into deep rooms (e^-139 at the back of willow_garage), and the
// operator-dependent P reproduces that fall between coarse nodes only roughly. A coarse
// correction then reaches the deep rooms with a relative error of its own, which the next
// cycles must remove: the deep rooms settle about 10 units of ln q a cycle, and they set the
// cycle count (docs/numerics.md, "Where the error of the q-space cycles sits, by depth"). With
// P fitted to a field of the right shape the coarse levels see that fall: willow_garage 16 ->
// 6 cycles. Each weight of a fine node f is multiplied by t_f / sum_J P_fJ t_J, clamped to
// [1/2, 2] (wider clamps, or fitting to a rougher field, made some maps slower: numerics.md).
#include <algorithm>

#include "multigrid/galerkin.hpp"

namespace hbvp::detail {
namespace {

constexpr double kFitClamp = 2.0;

// Scales the weights `slots` of fine node f (value tf) by tf / (their sum against the coarse
// values tc), where that sum and tf are positive.
template <int N>
void fitRow(float* const (&w)[N], std::ptrdiff_t I, const double (&tc)[N], double tf) {
  double sum = 0.0;
  for (int k = 0; k < N; ++k) sum += static_cast<double>(w[k][I]) * tc[k];
  if (!(sum > 0.0 && tf > 0.0)) return;
  const double scale = std::clamp(tf / sum, 1.0 / kFitClamp, kFitClamp);
  for (int k = 0; k < N; ++k) w[k][I] = static_cast<float>(static_cast<double>(w[k][I]) * scale);
}

float* planeRow(UninitialisedLevelArray<float>& p, const GalerkinLevel& G, int slot, int J) {
  return p.data() + static_cast<std::size_t>(slot) * G.padded() + G.at(0, J);
}

}  // namespace

void fitEdgeWeights(UninitialisedLevelArray<float>& p, const GalerkinLevel& G, const FitField& t,
                    int J, int lo, int hi) {
  float* const h[2] = {planeRow(p, G, kH0, J), planeRow(p, G, kH1, J)};
  float* const v[2] = {planeRow(p, G, kV0, J), planeRow(p, G, kV1, J)};
  for (int I = lo; I <= hi; ++I) {
    const double c = t.at(2 * I, 2 * J);
    fitRow(h, I, {c, t.at(2 * I + 2, 2 * J)}, t.at(2 * I + 1, 2 * J));
    fitRow(v, I, {c, t.at(2 * I, 2 * J + 2)}, t.at(2 * I, 2 * J + 1));
  }
}

void fitCellWeights(UninitialisedLevelArray<float>& p, const GalerkinLevel& G, const FitField& t,
                    int J, int lo, int hi) {
  float* const d[4] = {planeRow(p, G, kD00, J), planeRow(p, G, kD10, J), planeRow(p, G, kD01, J),
                       planeRow(p, G, kD11, J)};
  for (int I = lo; I <= hi; ++I) {
    fitRow(d, I,
           {t.at(2 * I, 2 * J), t.at(2 * I + 2, 2 * J), t.at(2 * I, 2 * J + 2),
            t.at(2 * I + 2, 2 * J + 2)},
           t.at(2 * I + 1, 2 * J + 1));
  }
}

bool GalerkinHierarchy::fitTo(const QLevel& fine) {
  if (levels_.empty() || !levels_[0].symmetric) return false;
  const FitField t{fine.u.data(), fine.stride, fine.w, fine.h};
  coarsenAll(fine, &t);
  fitted_ = true;
  return true;
}

}  // namespace hbvp::detail
