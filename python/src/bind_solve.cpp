// hbvp.solve, hbvp.solve_anytime and hbvp.check; Solution and SolveReport.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "common.hpp"
#include "hbvp/anytime.hpp"
#include "hbvp/error.hpp"
#include "hbvp/solver.hpp"
#include "json/report_json.hpp"

namespace hbvp::python {

const Grid<double>& SolutionData::clearance() {
  std::call_once(clearance_once_, [this] { clearance_ = clearanceMap(problem); });
  return clearance_;
}

// The solve options of the Python keywords (None: the library's default).
// As the CLI's: the paper's methods (GS, SOR, HBVP in paper mode) stop on the paper's update
// norm at 1e-3, the default on its relative residual.
SolverOptions solverOptions(const std::string& method, bool paper, std::optional<double> tolerance,
                            std::optional<double> time_limit, std::optional<int> threads,
                            std::optional<int> max_iterations) {
  SolverOptions o;
  o.method = parseMethod(method);
  if (paper && o.method == Method::Hbvp) o.method = Method::HbvpPaper;
  if (o.method == Method::Gs || o.method == Method::GsRedBlack || o.method == Method::Sor ||
      o.method == Method::HbvpPaper) {
    o.criterion = StopCriterion::UpdateMaxNorm;
    o.tolerance = 1e-3;
  }
  if (tolerance) o.tolerance = *tolerance;
  if (time_limit) o.time_limit_s = *time_limit;
  if (threads) o.threads = *threads;
  if (max_iterations) o.max_iterations = *max_iterations;
  o.validate();
  o.interrupt = signalPoll();
  return o;
}

ProblemOptions problemOptions(const MapData& map, double epsilon,
                              std::pair<double, double> direction_rc, double cost_weight) {
  ProblemOptions po;
  po.unknown = map.unknown;
  po.perturbation.epsilon = epsilon;
  po.perturbation.direction = {direction_rc.second, direction_rc.first};
  po.cost_weight = cost_weight;
  return po;
}

namespace {

// JSON text to Python objects, through the json module: to_dict() is then exactly the CLI's.
py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// The Python object of a SolutionData: its field array views the C++ buffer.
py::array fieldView(const py::object& self) {
  SolutionData& s = self.cast<SolutionData&>();
  py::array_t<double> a({s.field.height(), s.field.width()}, s.field.log_q.data(), self);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace

void bindSolve(py::module_& m) {
  py::class_<SolveReport>(m, "SolveReport", "Why and how a solve stopped (C++ SolveReport)")
      .def_property_readonly("method", [](const SolveReport& r) { return toString(r.method); })
      .def_property_readonly("criterion",
                             [](const SolveReport& r) { return toString(r.criterion); })
      .def_property_readonly("reason", [](const SolveReport& r) { return toString(r.reason); })
      .def_property_readonly(
          "path", [](const SolveReport& r) { return toString(r.path); },
          "the solver whose field this is: q-space, log-space, exact-tree, ...")
      .def_property_readonly("converged", &SolveReport::converged)
      .def_readonly("levels", &SolveReport::levels)
      .def_readonly("iterations", &SolveReport::iterations)
      .def_readonly("residual", &SolveReport::residual)
      .def_readonly("max_relative_residual", &SolveReport::max_relative_residual)
      .def_readonly("time_ms", &SolveReport::time_ms)
      .def_readonly("setup_ms", &SolveReport::setup_ms)
      .def_readonly("note", &SolveReport::note)
      .def_readonly("warm_started", &SolveReport::warm_started)
      .def_readonly("local_relaxations", &SolveReport::local_relaxations)
      .def_readonly("threads", &SolveReport::threads)
      .def_readonly("history", &SolveReport::history)
      .def_property_readonly(
          "attempts", [](const SolveReport& r) { return toPython(json::toJson(r)["attempts"]); })
      .def_property_readonly(
          "per_level", [](const SolveReport& r) { return toPython(json::toJson(r)["per_level"]); })
      .def_property_readonly("box",
                             [](const SolveReport& r) {
                               // (row, col, rows, cols), numpy's order
                               return py::make_tuple(r.box.origin.y, r.box.origin.x, r.box.height,
                                                     r.box.width);
                             })
      .def("brief", &SolveReport::brief)
      .def(
          "to_dict", [](const SolveReport& r) { return toPython(json::toJson(r)); },
          "the CLI's JSON 'solve' object (`hbvp plan --json`), as a dict")
      .def("__repr__", [](const SolveReport& r) { return "<hbvp.SolveReport " + r.brief() + ">"; });

  py::class_<SolutionData, SolutionPtr>(m, "Solution", "A solved potential field")
      .def_property_readonly("field", &fieldView,
                             "ln q, float64 (H, W), read-only: 0 at goals, -inf at obstacles and "
                             "cells cut off from every goal. A view of the C++ buffer (no copy).")
      .def_property_readonly(
          "report", [](const SolutionData& s) -> const SolveReport& { return s.report; },
          py::return_value_policy::reference_internal)
      .def_property_readonly("converged",
                             [](const SolutionData& s) { return s.report.converged(); })
      .def_property_readonly(
          "shape",
          [](const SolutionData& s) { return py::make_tuple(s.field.height(), s.field.width()); })
      .def_readonly("level", &SolutionData::level)
      .def_readonly("scale", &SolutionData::scale)
      .def_readonly("ready_ms", &SolutionData::ready_ms)
      .def_property_readonly("occupancy",
                             [](const SolutionData& s) {
                               py::array_t<bool> out({s.problem.height(), s.problem.width()});
                               bool* p = out.mutable_data();
                               for (Node n : s.problem.nodes.values()) *p++ = n == Node::Obstacle;
                               return out;
                             })
      .def_property_readonly("goals",
                             [](const SolutionData& s) {
                               py::array_t<bool> out({s.problem.height(), s.problem.width()});
                               bool* p = out.mutable_data();
                               for (Node n : s.problem.nodes.values()) *p++ = n == Node::Goal;
                               return out;
                             })
      .def("__repr__", [](const SolutionData& s) {
        return "<hbvp.Solution " + std::to_string(s.field.height()) + " x " +
               std::to_string(s.field.width()) + ": " + s.report.brief() + ">";
      });

  m.def(
      "_solve",
      [](const MapPtr& map, const CellArray& goals, double epsilon,
         std::pair<double, double> direction, const std::string& method, bool paper,
         std::optional<double> tolerance, std::optional<double> time_limit,
         std::optional<int> threads, std::optional<int> max_iterations, double cost_weight) {
        const SolverOptions o =
            solverOptions(method, paper, tolerance, time_limit, threads, max_iterations);
        auto s = std::make_shared<SolutionData>();
        {
          const py::gil_scoped_release nogil;
          s->problem = makeProblem(map->map, goalCells(*map, goals),
                                   problemOptions(*map, epsilon, direction, cost_weight));
          s->map = map;
          Solution sol = solve(s->problem, o);
          s->field = std::move(sol.field);
          s->report = std::move(sol.report);
          s->ready_ms = s->report.time_ms;
        }
        rethrowIfInterrupted(s->report);
        return s;
      },
      py::arg("map"), py::arg("goals"), py::arg("epsilon"), py::arg("direction"), py::arg("method"),
      py::arg("paper"), py::arg("tolerance"), py::arg("time_limit"), py::arg("threads"),
      py::arg("max_iterations"), py::arg("cost_weight"));

  m.def(
      "_solve_anytime",
      [](const MapPtr& map, const CellArray& goals, double epsilon,
         std::pair<double, double> direction, const std::string& method, bool paper,
         std::optional<double> tolerance, std::optional<double> time_limit,
         std::optional<int> threads, int levels, int min_side, const py::object& on_level,
         double cost_weight) {
        AnytimeOptions ao;
        ao.solver = solverOptions(method, paper, tolerance, time_limit, threads, std::nullopt);
        ao.levels = levels;
        ao.min_side = min_side;
        ao.validate();
        // The callback runs with the GIL; a Python exception in it stops the solve and is
        // raised once the solve has unwound.
        struct CallbackFailed {};
        LevelObserver observer;
        if (!on_level.is_none()) {
          observer = [&on_level](const LevelField& lf) {
            const py::gil_scoped_acquire gil;
            try {
              on_level(lf.level, gridArray(lf.field.log_q), lf.ready_ms);
            } catch (py::error_already_set& e) {
              e.restore();
              throw CallbackFailed{};
            }
          };
        }
        std::vector<LevelField> out;
        try {
          const py::gil_scoped_release nogil;
          const Problem fine = makeProblem(map->map, goalCells(*map, goals),
                                           problemOptions(*map, epsilon, direction, cost_weight));
          out = solveAnytime(fine, ao, observer);
        } catch (const CallbackFailed&) {
          throw py::error_already_set();
        }
        std::vector<SolutionPtr> result;
        for (LevelField& lf : out) {
          auto s = std::make_shared<SolutionData>();
          s->problem = std::move(lf.problem);
          s->field = std::move(lf.field);
          s->report = std::move(lf.report);
          s->level = lf.level;
          s->scale = lf.scale;
          s->ready_ms = lf.ready_ms;
          if (lf.level == 0) s->map = map;
          rethrowIfInterrupted(s->report);
          result.push_back(std::move(s));
        }
        return result;
      },
      py::arg("map"), py::arg("goals"), py::arg("epsilon"), py::arg("direction"), py::arg("method"),
      py::arg("paper"), py::arg("tolerance"), py::arg("time_limit"), py::arg("threads"),
      py::arg("levels"), py::arg("min_side"), py::arg("on_level"), py::arg("cost_weight"));

  py::class_<ValidityReport>(m, "CheckReport",
                             "How many reachable free cells descend to a goal (`hbvp check`)")
      .def_readonly("reachable_cells", &ValidityReport::reachable_cells)
      .def_readonly("valid_cells", &ValidityReport::valid_cells)
      .def_readonly("valid_fraction", &ValidityReport::valid_fraction)
      .def_property_readonly(
          "invalid_examples",
          [](const ValidityReport& v) { return cellsArray(v.invalid_examples); },
          "(K, 2) int64 (row, col): up to 20 cells whose descent fails")
      .def(
          "to_dict", [](const ValidityReport& v) { return toPython(json::toJson(v)); },
          "the figures of `hbvp check --json` (its invalid_examples as the CLI's [x, y])")
      .def("__repr__", [](const ValidityReport& v) {
        return "<hbvp.CheckReport " + std::to_string(v.valid_cells) + " of " +
               std::to_string(v.reachable_cells) + " reachable cells valid>";
      });

  m.def(
      "check",
      [](const SolutionPtr& s, std::optional<int> threads) {
        if (threads && *threads < 0) {
          throw InputError("threads = " + std::to_string(*threads) + ": must be >= 0");
        }
        const py::gil_scoped_release nogil;
        return checkValidity(s->problem, s->field, threads.value_or(0));
      },
      py::arg("solution"), py::arg("threads") = py::none(),
      R"doc(Discrete validity of a solved field, as `hbvp check`: a free cell is valid when
steepest descent over its 8 neighbours reaches a goal.)doc");
}

}  // namespace hbvp::python
