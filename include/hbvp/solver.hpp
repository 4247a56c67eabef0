#pragma once
// Solving the BVP: options in (solve_options.hpp), field and report out (solve_report.hpp).
#include <memory>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/solve_options.hpp"
#include "hbvp/solve_report.hpp"

namespace hbvp {

/// Solves `problem` with `options`. Throws InputError for invalid options or problem.
/// Thread-safe. Each calling thread keeps the levels and scratch arrays of its last solve for
/// the next (about 100 bytes per cell of the largest map it solved, until the thread ends),
/// as a Solver does; a Solver gives that memory a lifetime of its own.
Solution solve(const Problem& problem, const SolverOptions& options = {});
/// Same, warm-started from `initial` (ln q of an earlier solve of a nearby problem, same
/// size; obstacles, goals and newly opened cells need not be consistent). Used by replanning.
/// Methods without warm-start support solve cold and say so in SolveReport::note.
Solution solve(const Problem& problem, const SolverOptions& options, const Field& initial);

namespace detail {
struct SolverWorkspace;
}

/// A solver that keeps its levels, operators' storage and scratch arrays between solves, for
/// a robot that re-solves maps of one size at a fixed rate: every solve after the first runs
/// in memory it has already touched, and updates its Galerkin coarse levels only around the
/// cells that changed since its last problem. Its memory is freed with it. Results are those
/// of solve(), bit for bit. Not thread-safe: one per thread.
class Solver {
 public:
  /// Throws InputError for invalid options.
  explicit Solver(SolverOptions options = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  const SolverOptions& options() const { return options_; }
  Solution solve(const Problem& problem);
  /// Warm-started, as hbvp::solve(problem, options, initial).
  Solution solve(const Problem& problem, const Field& initial);

 private:
  SolverOptions options_;
  std::unique_ptr<detail::SolverWorkspace> workspace_;
};

/// Max relative residual of eq. (2) of a field, evaluated in log space, over free cells with
/// finite ln q: max |sum_nb w_nb q_nb / q_c - 1|. Cells with -inf (cut off) are skipped.
double maxRelativeResidual(const Problem& problem, const Field& field);

}  // namespace hbvp
