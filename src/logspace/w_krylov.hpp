#pragma once
// Preconditioned BiCGStab for the w-system (I - B) d = r of w_system.hpp.
#include <functional>
#include <vector>

#include "logspace/w_amg.hpp"
#include "logspace/w_system.hpp"

namespace hbvp::detail {

struct KrylovResult {
  int iterations = 0;
  /// max_j |rho_j| / max(1 + d_j, floor): the relative residual of eq. (2) after the update
  /// l += ln(1 + d), as estimated from the recurrence residual rho.
  double predicted = 0.0;
  bool breakdown = false;
};

/// Scratch vectors, allocated once per solve (n + 1 entries each).
struct KrylovWork {
  std::vector<double> r, rhat, p, v, s, t, phat, shat, best;
  KrylovWork() = default;
  explicit KrylovWork(std::size_t size) { resize(size); }
  void reserve(std::size_t size) {
    for (auto* x : {&r, &rhat, &p, &v, &s, &t, &phat, &shat, &best}) x->reserve(size);
  }
  void resize(std::size_t size) {
    for (auto* x : {&r, &rhat, &p, &v, &s, &t, &phat, &shat, &best}) x->assign(size, 0.0);
  }
};

/// When solveBicgstab stops, and what it predicts.
struct KrylovOptions {
  double target = 0.0;       // stop once the predicted relative residual is <= target
  int max_iterations = 0;    // BiCGStab iterations
  double floor = 0.05;       // bounds 1 + d from below in the prediction (the caller clamps alike)
  double rel2 = 0.0;         // also stop once ||rho||_2 <= rel2 * ||r||_2 (0: never)
  bool solve_for_w = false;  // d is w itself (the band sweep's first stage), not 1 + d's step
  /// 0: d is the last iterate. Else d is the iterate of least predicted residual, d = 0
  /// included, and the solve stops after `stall` iterations that found none less: BiCGStab's
  /// residual is not monotone, and where its preconditioner fails (strong drift) it grows.
  int stall = 0;
};

/// Solves (I - B) d = sys.rhs from d = 0 until the predicted relative residual is <= target,
/// or max_iterations. `amg` is the preconditioner (its update() must have been called for the
/// current b). Also stops when `stop` says so (checked before each iteration: one band's solve
/// on a large map can take half a second).
KrylovResult solveBicgstab(const WSystem& sys, WAmg& amg, std::vector<double>& d, KrylovWork& work,
                           const KrylovOptions& options, const std::function<bool()>& stop = {});

}  // namespace hbvp::detail
