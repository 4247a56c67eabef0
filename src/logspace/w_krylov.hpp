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
  std::vector<double> r, rhat, p, v, s, t, phat, shat;
  KrylovWork() = default;
  explicit KrylovWork(std::size_t size) { resize(size); }
  void reserve(std::size_t size) {
    for (auto* x : {&r, &rhat, &p, &v, &s, &t, &phat, &shat}) x->reserve(size);
  }
  void resize(std::size_t size) {
    for (auto* x : {&r, &rhat, &p, &v, &s, &t, &phat, &shat}) x->assign(size, 0.0);
  }
};

/// Solves (I - B) d = sys.rhs from d = 0 until the predicted relative residual is <= target,
/// or max_iterations. `floor` bounds 1 + d from below in the prediction (the caller clamps
/// the update the same way).
/// `amg` is the preconditioner (its update() must have been called for the current b).
/// Also stops once ||rho||_2 <= rel2 * ||r||_2 (0: never), and when `stop` says so (checked
/// before each iteration: one band's solve on a large map can take half a second).
KrylovResult solveBicgstab(const WSystem& sys, WAmg& amg, std::vector<double>& d, KrylovWork& work,
                           double target, int max_iterations, double floor, double rel2 = 0.0,
                           bool solve_for_w = false, const std::function<bool()>& stop = {});

}  // namespace hbvp::detail
