#pragma once
// What a Solver keeps between solves (solver.hpp): each solver family's scratch, which that
// family defines and fills.
#include "exact/log_layers.hpp"
#include "exact/log_tree.hpp"
#include "logspace/log_workspace.hpp"
#include "multigrid/fmg.hpp"

namespace hbvp::detail {

struct SolverWorkspace {
  FmgScratch fmg;       // the q-space FMG's levels (multigrid/fmg.hpp)
  LogScratch log;       // the log-space solver's (logspace/log_workspace.hpp)
  TreeScratch tree;     // the tree solver's (exact/log_tree.hpp)
  LayerScratch layers;  // the layer solver's (exact/log_layers.hpp)
};

}  // namespace hbvp::detail
