// hbvp.Replanner: edits and goal moves collected, then one warm re-solve (C++ Replanner).
#include <pybind11/stl.h>

#include "common.hpp"
#include "hbvp/error.hpp"
#include "hbvp/replan.hpp"
#include "hbvp/solver.hpp"
#include "json/report_json.hpp"

namespace hbvp::python {
namespace {

// What Python holds: the C++ Replanner, the edits since the last solve, and the last step.
class PyReplanner {
 public:
  PyReplanner(const MapPtr& map, const CellArray& goals, double epsilon,
              std::pair<double, double> direction, std::optional<double> tolerance,
              std::optional<int> threads, double cost_weight)
      : unknown_(map->unknown) {
    const ProblemOptions po = problemOptions(*map, epsilon, direction, cost_weight);
    SolverOptions so;
    if (tolerance) so.tolerance = *tolerance;
    if (threads) so.threads = *threads;
    so.validate();
    so.interrupt = signalPoll();
    const std::vector<Cell> cells = goalCells(*map, goals);
    {
      const py::gil_scoped_release nogil;
      replanner_.emplace(map->map, cells, po, so);
    }
    rethrowIfInterrupted(replanner_->lastReport());
  }

  // rects: (K, 4) int64 of half-open (row0, col0, row1, col1), checked in Python.
  void edit(const CellArray& rects, EditKind kind) {
    const auto r = rects.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i) {
      pending_.push_back({kind,
                          {static_cast<int>(r(i, 1)), static_cast<int>(r(i, 0))},
                          {static_cast<int>(r(i, 3)) - 1, static_cast<int>(r(i, 2)) - 1}});
    }
  }

  // Checked against the map as the pending edits leave it.
  void moveGoal(const CellArray& goals) {
    MapData next{replanner_->map(), unknown_};
    for (const CellEdit& e : pending_) {
      for (int y = e.min.y; y <= e.max.y; ++y) {
        for (int x = e.min.x; x <= e.max.x; ++x) {
          next.map.cells(x, y) =
              e.kind == EditKind::Obstacle ? Occupancy::Obstacle : Occupancy::Free;
        }
      }
    }
    next.map.goals.clear();
    goals_ = goalCells(next, goals);
  }

  SolutionPtr solve() {
    if (!pending_.empty() || goals_) {
      std::vector<CellEdit> edits = pending_;
      if (goals_) {  // the old goals become free cells, the new ones goals, in the same step
        for (Cell g : replanner_->goals()) edits.push_back({EditKind::Free, g, g});
        for (Cell g : *goals_) edits.push_back({EditKind::Goal, g, g});
      }
      {
        const py::gil_scoped_release nogil;
        step_ = replanner_->apply(edits);  // on an InputError nothing changes, edits stay pending
      }
      pending_.clear();
      goals_.reset();
      rethrowIfInterrupted(step_->solve);
    }
    return current();
  }

  SolutionPtr current() const {
    auto s = std::make_shared<SolutionData>();
    s->problem = replanner_->problem();
    s->field = replanner_->field();
    s->report = replanner_->lastReport();
    s->map = std::make_shared<MapData>(MapData{replanner_->map(), unknown_});
    s->ready_ms = s->report.time_ms;
    return s;
  }

  py::object lastStep() const {
    if (!step_) return py::none();
    py::dict d;
    d["cells_changed"] = step_->cells_changed;
    d["warm"] = step_->warm;
    d["time_ms"] = step_->time_ms;
    d["solve"] = py::module_::import("json").attr("loads")(json::toJson(step_->solve).dump());
    return d;
  }

  std::size_t pendingEdits() const { return pending_.size(); }

 private:
  UnknownPolicy unknown_;
  std::optional<Replanner> replanner_;
  std::vector<CellEdit> pending_;
  std::optional<std::vector<Cell>> goals_;
  std::optional<ReplanReport> step_;
};

}  // namespace

void bindReplan(py::module_& m) {
  py::class_<PyReplanner>(m, "_Replanner")
      .def(py::init<const MapPtr&, const CellArray&, double, std::pair<double, double>,
                    std::optional<double>, std::optional<int>, double>(),
           py::arg("map"), py::arg("goals"), py::arg("epsilon"), py::arg("direction"),
           py::arg("tolerance"), py::arg("threads"), py::arg("cost_weight"))
      .def("set_obstacles",
           [](PyReplanner& r, const CellArray& rects) { r.edit(rects, EditKind::Obstacle); })
      .def("set_free",
           [](PyReplanner& r, const CellArray& rects) { r.edit(rects, EditKind::Free); })
      .def("move_goal", &PyReplanner::moveGoal)
      .def("solve", &PyReplanner::solve)
      .def_property_readonly("solution", &PyReplanner::current)
      .def_property_readonly("last_step", &PyReplanner::lastStep)
      .def_property_readonly("pending_edits", &PyReplanner::pendingEdits);
}

}  // namespace hbvp::python
