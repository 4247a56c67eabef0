#pragma once
// The multiplicative-correction system of the log-space solver.
//
// Given an estimate l of ln q on the free cells reachable from a goal, the ratio w = q / e^l
// satisfies the LINEAR system (eq. (2) divided by e^(l_c))
//   w_c - sum_nb b_nb w_nb = g_c,   b_nb = a_nb e^(l_nb - l_c),   g_c = sum_goal-nb a e^(-l_c),
// whose coefficients are O(1) however small q is. With d = w - 1 it reads (I - B) d = r where
// r_c = sum_nb b_nb + g_c - 1 is exactly the relative residual of eq. (2) at l. After
// l <- l + ln(1 + d) the new relative residual is -rho_c / (1 + d_c), rho = (I - B) d - r: the
// update is exact up to the linear solver's residual, there is no linearisation error.
//
// Unknowns are numbered "farthest first": the reverse of the march order, so every cell comes
// before the neighbour it was marched from. In that order the incomplete LU factorisation
// (DILU; a 5-point grid graph has no triangles, so ILU(0) only changes the diagonal) is an
// exact factorisation on any tree-shaped region such as a perfect maze of 1-wide corridors.
#include <cstdint>
#include <functional>
#include <vector>

#include "logspace/log_common.hpp"

namespace hbvp::detail {

struct WSystem {
  std::size_t n = 0;                    // unknowns; index n is a zero dummy (no neighbour)
  std::vector<std::uint32_t> cell;      // padded index of unknown j
  std::vector<std::uint32_t> nb[4];     // neighbour unknown in direction k, or n
  std::vector<double> a[4];             // stencil weight towards neighbour k (0 if none)
  std::vector<double> fixed_weight[4];  // weight towards a fixed (Dirichlet) neighbour k
  std::vector<double> fixed_l[4];       // its ln q
  std::vector<double> inv_diag;         // 1 / D_j of the DILU factorisation
  // Coefficients at the current l (setCoefficients):
  std::vector<double> b[4];
  std::vector<double> rhs;  // r = relative residual

  /// Unknowns: the cells of `order` (goal side first), numbered farthest first. Every other
  /// neighbour with a finite value in `fixed` (padded ln q; goals hold 0) is a Dirichlet
  /// condition, the rest count as q = 0. `compact` is scratch of pp.size() entries, all
  /// 0xffffffff (allocated here if empty) and left so, so that a band costs O(band), not O(map).
  /// Builds in place (keeps the vectors' capacity: no allocation once reserved). `stop`, when
  /// given, is asked once the vectors are filled: true leaves the system unfinished and returns
  /// false (build again before use; `compact` stays clean).
  bool build(const PaddedProblem& pp, const std::vector<std::uint32_t>& order,
             const std::vector<double>& fixed, std::vector<std::uint32_t>& compact,
             const std::function<bool()>& stop = {});

  /// Capacity for `size` entries per vector (n + 1), so that later builds allocate nothing.
  void reserve(std::size_t size);

  /// b and r at l (compact, size n + 1). Returns max |r|.
  double setCoefficients(const std::vector<double>& l);
  /// y = (I - B) x.
  void multiply(const std::vector<double>& x, std::vector<double>& y) const;
  /// z = M^-1 v with M = (D + L)(I + D^-1 U), the DILU factorisation of I - B.
  void precondition(const std::vector<double>& v, std::vector<double>& z) const;

 private:
  mutable std::vector<double> scratch_;  // forward-solve result of precondition()
};

}  // namespace hbvp::detail
