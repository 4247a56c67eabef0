#pragma once
// Storage shared by every linear solve of one log-space solve: the band sweep's bands and the
// polish cycles reuse one w-system, one AMG hierarchy and one set of Krylov vectors.
//
// Why: each band (and the polish) rebuilds these for a different set of unknowns. Rebuilt in
// fresh vectors, every band paid for new pages (measured on umass, 218 x 700: 24k minor page
// faults, a quarter of the solve time on this VM); reserved once for every free cell, the
// builds only overwrite memory that is already mapped.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "logspace/log_common.hpp"
#include "logspace/log_march.hpp"
#include "logspace/w_amg.hpp"
#include "logspace/w_krylov.hpp"
#include "logspace/w_system.hpp"

namespace hbvp::detail {

struct LogWorkspace {
  WSystem sys;
  WAmg amg;
  KrylovWork work;
  std::vector<double> d;               // the Krylov solution, n + 1 entries
  std::vector<std::uint32_t> compact;  // WSystem::build scratch, pp.size() entries

  /// Reserves for systems of up to `max_unknowns` unknowns (more still works: vectors grow).
  LogWorkspace(const PaddedProblem& pp, std::size_t max_unknowns) : amg(sys, pp.width) {
    reserve(max_unknowns);
  }
  void reserve(std::size_t max_unknowns) {
    sys.reserve(max_unknowns + 1);
    amg.reserve(max_unknowns + 1);
    work.reserve(max_unknowns + 1);
    d.reserve(max_unknowns + 1);
  }
  LogWorkspace(const LogWorkspace&) = delete;  // amg refers to sys
  LogWorkspace& operator=(const LogWorkspace&) = delete;

  /// Builds the system for `order` (goal side first) at the fixed values `fixed`, its AMG
  /// hierarchy and Krylov vectors of the new size. `stop` (a time limit or an interrupt) is
  /// asked between the steps and the AMG levels, since the whole map's setup is long: false
  /// when it stopped the build.
  bool build(const PaddedProblem& pp, const std::vector<std::uint32_t>& order,
             const std::vector<double>& fixed, const std::function<bool()>& stop = {}) {
    if (!sys.build(pp, order, fixed, compact, stop) || (stop && stop()) ||
        !amg.build(pp.width, stop)) {
      return false;
    }
    work.resize(sys.n + 1);
    d.assign(sys.n + 1, 0.0);
    return true;
  }
};

/// Free cells of the problem: an upper bound on the unknowns of any of its systems.
inline std::size_t countFree(const PaddedProblem& pp) {
  return static_cast<std::size_t>(std::count(pp.nodes.begin(), pp.nodes.end(), Node::Free));
}

/// The band sweep's arrays (log_bands.hpp): l is its result.
struct BandScratch {
  std::vector<double> l, lc;
  std::vector<std::uint8_t> done;
  std::vector<std::uint32_t> front, band, next_front;
  MarchScratch march;
};

/// Everything one log-space solve allocates but its result, kept by a Solver between solves
/// (SolverWorkspace) so that a re-solve overwrites memory already mapped: on maze512-1-0,
/// whose every solve took this path before the tree solver (log_tree.hpp), first-touch page
/// faults were about a quarter of a re-solve's time.
struct LogScratch {
  PaddedProblem pp;
  std::optional<LogWorkspace> ws;
  BandScratch bands;
  std::vector<std::uint32_t> order, holes, queue;
  std::vector<double> init, l, padded;
  std::vector<std::uint8_t> queued;

  /// pp for `problem`, and the workspace reserved for as many unknowns as it has free cells.
  LogWorkspace& prepare(const Problem& problem) {
    pp.assign(problem);
    const std::size_t n = countFree(pp);
    if (ws) {
      ws->reserve(n);
    } else {
      ws.emplace(pp, n);
    }
    return *ws;
  }
};

}  // namespace hbvp::detail
