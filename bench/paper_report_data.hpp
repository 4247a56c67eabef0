#pragma once
// Everything one bench_paper run measured, handed to the report writers.
#include <map>
#include <string>
#include <vector>

#include "paper_methods.hpp"
#include "paper_perf.hpp"
#include "paper_quality.hpp"

namespace hbvp::bench {

struct MapInfo {
  std::string name, kind, goal_rule;
};

struct Report {
  bool quick = false;
  double budget_s = 2.0, map_budget_s = 2.0, total_s = 0.0;
  int envs = 10;
  unsigned cores = 1;
  bool loaded = false;  // load average above the core count during the run
  std::string cpu, date, load_start, load_end;
  std::vector<int> sizes;
  std::map<int, int> envs_run;  // environments actually run per size (time guard)
  std::vector<Measurement> measurements;
  std::vector<PathRow> paths;
  std::vector<MapInfo> maps;
  std::vector<LevelPath> levels;
  StreamResult stream;
  std::vector<KernelRow> kernels;
  std::vector<ConvergenceRow> convergence;
};

}  // namespace hbvp::bench
