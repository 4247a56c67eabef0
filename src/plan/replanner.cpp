// Replanning: cell edits mapped into the problem, then a warm re-solve from the current field.
#include "hbvp/replan.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "hbvp/error.hpp"

namespace hbvp {

std::string_view toString(EditKind k) {
  switch (k) {
    case EditKind::Free:
      return "free";
    case EditKind::Obstacle:
      return "obstacle";
    case EditKind::Unknown:
      return "unknown";
    case EditKind::Goal:
      return "goal";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Built by appending: GCC 12 warns falsely (-Wrestrict) on chains of operator+ here.
std::string editText(const CellEdit& e) {
  std::string s = "edit ";
  s += toString(e.kind);
  bool first = true;
  for (Cell c : {e.min, e.max}) {
    s += first ? " (" : "-(";
    first = false;
    s += std::to_string(c.x);
    s += ',';
    s += std::to_string(c.y);
    s += ')';
  }
  return s;
}

}  // namespace

Replanner::Replanner(OccupancyMap map, std::span<const Cell> goals, ProblemOptions problem_options,
                     SolverOptions solver_options)
    : map_(std::move(map)),
      goals_(goals.empty() ? map_.goals : std::vector<Cell>(goals.begin(), goals.end())),
      problem_options_(problem_options),
      solver_(std::move(solver_options)) {
  problem_ = makeProblem(map_, goals_, problem_options_);
  solution_ = solver_.solve(problem_);
}

ReplanReport Replanner::apply(std::span<const CellEdit> edits) {
  const auto t0 = Clock::now();
  for (const CellEdit& e : edits) {
    const std::string what = editText(e);
    if (!map_.cells.contains(e.min) || !map_.cells.contains(e.max)) {
      throw InputError(what + ": outside the " + std::to_string(map_.width()) + "x" +
                       std::to_string(map_.height()) + " map");
    }
    if (e.min.x > e.max.x || e.min.y > e.max.y) {
      throw InputError(what + ": the first corner must be the top-left one");
    }
  }
  OccupancyMap next_map = map_;
  Grid<std::uint8_t> is_goal(map_.width(), map_.height(), 0);
  for (Cell g : goals_) is_goal[g] = 1;
  for (const CellEdit& e : edits) {
    for (int y = e.min.y; y <= e.max.y; ++y) {
      for (int x = e.min.x; x <= e.max.x; ++x) {
        switch (e.kind) {
          case EditKind::Free:
            next_map.cells(x, y) = Occupancy::Free;
            break;
          case EditKind::Obstacle:
            next_map.cells(x, y) = Occupancy::Obstacle;
            break;
          case EditKind::Unknown:
            next_map.cells(x, y) = Occupancy::Unknown;
            break;
          case EditKind::Goal:
            next_map.cells(x, y) = Occupancy::Free;
            break;
        }
        is_goal(x, y) = e.kind == EditKind::Goal;
      }
    }
  }
  std::vector<Cell> next_goals;
  for (std::size_t i = 0; i < is_goal.size(); ++i) {
    if (is_goal.values()[i]) next_goals.push_back(is_goal.cellAt(i));
  }
  if (next_goals.empty()) throw InputError("edit step leaves no goal cell");
  next_map.goals.clear();  // goals live in goals_; the map keeps only occupancy
  const Problem next = makeProblem(next_map, next_goals, problem_options_);
  return resolve(next, std::move(next_goals), std::move(next_map), t0);
}

ReplanReport Replanner::moveGoals(std::span<const Cell> goals) {
  const auto t0 = Clock::now();
  if (goals.empty()) throw InputError("moveGoals: no goal cell");
  const Problem next = makeProblem(map_, goals, problem_options_);
  return resolve(next, std::vector<Cell>(goals.begin(), goals.end()), map_, t0);
}

ReplanReport Replanner::resolve(const Problem& next, std::vector<Cell> next_goals,
                                OccupancyMap next_map, Clock::time_point t0) {
  ReplanReport r;
  for (std::size_t i = 0; i < next.nodes.size(); ++i) {
    r.cells_changed += next.nodes.values()[i] != problem_.nodes.values()[i];
  }
  Solution s = solver_.solve(next, solution_.field);  // in the buffers of the last solve
  r.warm = s.report.warm_started;
  r.solve = s.report;
  map_ = std::move(next_map);
  goals_ = std::move(next_goals);
  problem_ = next;
  solution_ = std::move(s);
  r.time_ms = msSince(t0);
  return r;
}

StreamlineResult Replanner::path(GridPoint start, const StreamlineOptions& options) const {
  return traceStreamline(problem_, solution_.field, start, options);
}

}  // namespace hbvp
