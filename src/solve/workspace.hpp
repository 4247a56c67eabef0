#pragma once
// What a Solver keeps between solves (solver.hpp): the q-space attempt's solution level and
// its Galerkin coarse levels, rebuilt in place for each problem. Vectors re-assigned to the
// same size keep their buffers, so a re-solve of a map of the same size touches no fresh
// memory (about 2.5 ms per MB of first-touch page faults on the development VM).
#include <optional>

#include "multigrid/galerkin.hpp"
#include "solve/q_level.hpp"

namespace hbvp::detail {

struct SolverWorkspace {
  QLevel fine;
  std::optional<GalerkinHierarchy> galerkin;
};

}  // namespace hbvp::detail
