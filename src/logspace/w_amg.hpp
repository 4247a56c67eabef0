#pragma once
// Aggregation multigrid for the w-system (I - B) d = r (w_system.hpp), used as the
// preconditioner of BiCGStab. Coarse unknowns are aggregates: the unknowns of one 2x2 block of
// the level below that are connected to each other inside the block (so two corridors that
// pass through one block stay apart, and no coarse mask heuristics are needed). Prolongation
// is piecewise constant, restriction its transpose, coarse operators Galerkin A_c = P^T A P,
// which keep the row sums (the conditioned random walk stays a walk). The finest smoother is
// the DILU solve of WSystem (exact on tree-shaped corridors), coarse smoothers symmetric
// Gauss-Seidel, the coarsest level a dense LU.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "logspace/w_system.hpp"

namespace hbvp::detail {

class WAmg {
 public:
  /// Builds the aggregates and coarse sparsity patterns (once per solve).
  WAmg(const WSystem& fine, int padded_width);
  ~WAmg();
  /// Rebuilds for the current state of `fine` (reusing all storage). `stop`, when given, is
  /// asked before each level: true leaves the hierarchy unfinished and returns false (build
  /// again before use).
  bool build(int padded_width, const std::function<bool()>& stop = {});
  /// Capacity for fine systems of up to `size` (n + 1) unknowns and their coarse levels, so
  /// that later builds allocate nothing.
  void reserve(std::size_t size);
  struct Scratch;
  /// Recomputes the Galerkin coarse operators from the fine coefficients b (each outer step).
  void update();
  /// z = V-cycle(v): the preconditioner. z[n] is set to 0.
  void apply(const std::vector<double>& v, std::vector<double>& z);
  int levels() const { return static_cast<int>(count_) + 1; }
  std::size_t unknowns(int level) const;

 private:
  struct Level {
    std::size_t n = 0;
    std::vector<std::uint32_t> agg;  // unknown of the level below -> unknown here
    std::vector<std::uint32_t> rowptr, col;
    std::vector<double> val, diag;
    std::vector<std::uint32_t> entry_map;  // nonzero of the level below -> nonzero here
    std::vector<int> bx, by;               // block coordinates
    std::vector<double> x, b, r;           // scratch
  };
  void cycle(std::size_t li);  // solves level li (levels_[li]) for its b into its x
  void smooth(Level& lv, bool forward);
  void factorCoarsest();
  void solveCoarsest(Level& lv);

  const WSystem& fine_;
  std::vector<Level> levels_;  // a pool: the first count_ are in use
  std::size_t count_ = 0;
  std::unique_ptr<Scratch> scratch_;
  std::vector<int> fx_, fy_;
  std::vector<double> res0_, tmp_;  // fine-level scratch
  std::vector<double> lu_;          // dense LU of the coarsest level
  std::vector<std::size_t> piv_;
};

}  // namespace hbvp::detail
