#include "logspace/w_krylov.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/worst.hpp"

namespace hbvp::detail {
namespace {

double dot(const std::vector<double>& x, const std::vector<double>& y, std::size_t n) {
  double s = 0.0;
  for (std::size_t j = 0; j < n; ++j) s += x[j] * y[j];
  return s;
}

// max_j |res_j| / max(1 + d_j, floor)
double predicted(const std::vector<double>& res, const std::vector<double>& d, std::size_t n,
                 double floor, double shift) {
  double worst = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double v = std::abs(res[j]) / std::max(shift + d[j], floor);
    raiseWorst(worst, v);
  }
  return worst;
}

}  // namespace

KrylovResult solveBicgstab(const WSystem& sys, WAmg& amg, std::vector<double>& d, KrylovWork& w,
                           const KrylovOptions& o, const std::function<bool()>& stop) {
  const double shift = o.solve_for_w ? 0.0 : 1.0;
  const double target = o.target, floor = o.floor;
  const std::size_t n = sys.n;
  KrylovResult res;
  std::fill(d.begin(), d.end(), 0.0);
  // With o.stall: the least predicted residual so far, its iterate in w.best, and when.
  double least = std::numeric_limits<double>::infinity();
  int least_at = 0;
  const auto keep = [&](double predicted) {
    if (o.stall == 0 || !(predicted < least)) return;
    least = predicted;
    least_at = res.iterations;
    std::copy(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(n), w.best.begin());
  };
  w.r = sys.rhs;
  w.r[n] = 0.0;
  w.rhat = w.r;
  std::fill(w.p.begin(), w.p.end(), 0.0);
  std::fill(w.v.begin(), w.v.end(), 0.0);
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  res.predicted = predicted(w.r, d, n, floor, shift);
  keep(res.predicted);
  const double stop2 = o.rel2 * o.rel2 * dot(w.r, w.r, n);
  while (res.predicted > target && res.iterations < o.max_iterations) {
    if (stop && stop()) break;  // a time limit or an interrupt, between iterations
    if (o.stall > 0 && res.iterations - least_at >= o.stall) break;
    const double rho_new = dot(w.rhat, w.r, n);
    if (rho_new == 0.0 || !std::isfinite(rho_new)) {
      res.breakdown = true;
      break;
    }
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for (std::size_t j = 0; j < n; ++j) w.p[j] = w.r[j] + beta * (w.p[j] - omega * w.v[j]);
    amg.apply(w.p, w.phat);
    sys.multiply(w.phat, w.v);
    const double rv = dot(w.rhat, w.v, n);
    if (rv == 0.0 || !std::isfinite(rv)) {
      res.breakdown = true;
      break;
    }
    alpha = rho / rv;
    for (std::size_t j = 0; j < n; ++j) w.s[j] = w.r[j] - alpha * w.v[j];
    ++res.iterations;
    for (std::size_t j = 0; j < n; ++j) d[j] += alpha * w.phat[j];
    const double ps = predicted(w.s, d, n, floor, shift);
    keep(ps);
    if (ps <= target || dot(w.s, w.s, n) <= stop2) {
      res.predicted = ps;
      break;
    }
    amg.apply(w.s, w.shat);
    sys.multiply(w.shat, w.t);
    const double tt = dot(w.t, w.t, n);
    if (tt == 0.0 || !std::isfinite(tt)) {
      res.predicted = ps;
      res.breakdown = true;
      break;
    }
    omega = dot(w.t, w.s, n) / tt;
    for (std::size_t j = 0; j < n; ++j) {
      d[j] += omega * w.shat[j];
      w.r[j] = w.s[j] - omega * w.t[j];
    }
    res.predicted = predicted(w.r, d, n, floor, shift);
    keep(res.predicted);
    if (dot(w.r, w.r, n) <= stop2) break;
    if (omega == 0.0) {
      res.breakdown = true;
      break;
    }
  }
  if (o.stall > 0 && least < res.predicted) {
    std::copy(w.best.begin(), w.best.begin() + static_cast<std::ptrdiff_t>(n), d.begin());
    res.predicted = least;
  }
  d[n] = 0.0;
  return res;
}

}  // namespace hbvp::detail
