#pragma once
// Adaptive (work-list) relaxation of the solution level: Gauss-Seidel on the nodes whose
// relative residual is at or above a threshold, each relaxation queueing the neighbours it
// pushes there (U. Ruede, "Fully adaptive multigrid methods", SIAM J. Numer. Anal. 30, 1993).
//
// Under the relative criterion a V-cycle's last shortfall is often a few dozen nodes: after
// willow_garage's second cycle 87 of its 1.1 million reachable cells were above 1e-3, all at
// ln q < -120 (the rest below 5e-4), and about 300 updates brought every cell under it, where
// the third cycle costs a fifth of the solve. Where the shortfall is a smooth error over a deep
// room, relaxations only push it around; the caller's budget ends those attempts.
#include <cstddef>
#include <vector>

#include "kernels/level_memory.hpp"
#include "qspace/q_level.hpp"

namespace hbvp::detail {

struct WorklistOutcome {
  long long seeds = 0;        // nodes at or above the threshold when it started (budget + 1: more)
  long long relaxations = 0;  // Gauss-Seidel updates done
  /// Every free reachable node with q > 0 ended below the threshold (as evaluated node by node;
  /// a solver still takes its stopping norm from a full pass).
  bool drained = false;
};

/// Scratch of relaxAboveThreshold, kept by the caller so that a solve allocates it once.
/// Level memory (huge pages): a first attempt of 65,536 updates spent 8 ms in small-page faults.
struct WorklistScratch {
  LevelArray<std::size_t> queue;
  struct Undo {
    std::size_t node;
    double u;
  };
  LevelArray<Undo> undo;  // each update's node and its value before
};

/// On the solution level `L` (f = 0): seeds the queue with the free reachable nodes of rows
/// `rows` whose relative residual |sum w u_nb - u_c| / u_c is not below `threshold`, and
/// relaxes them first in, first out, queueing after each update its free reachable neighbours
/// that are now not below the threshold, until the queue is empty or `budget` updates were
/// done. More than `budget` seeds: nothing is relaxed. Not drained: every update is undone, so
/// that `L` is as it was.
WorklistOutcome relaxAboveThreshold(QLevel& L, const std::vector<int>& rows, double threshold,
                                    long long budget, WorklistScratch& scratch);
/// Undoes the updates of the last relaxAboveThreshold that drained (its outcome said so).
void undoRelaxations(QLevel& L, WorklistScratch& scratch);

}  // namespace hbvp::detail
