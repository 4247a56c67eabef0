// Paths: Solution.trace and trace_many (streamlines), hbvp.astar, hbvp.dijkstra, write_png.
#include <pybind11/stl.h>

#include <cstdio>

#include "common.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/writers.hpp"
#include "hbvp/search.hpp"

namespace hbvp::python {
namespace {

std::string rowCol(GridPoint p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%g, %g)", p.y, p.x);
  return text;
}

// A field that did not converge is never a plan.
void requirePlan(const SolutionData& s) {
  if (!s.report.converged()) {
    throw Error("the solve did not converge (" + s.report.brief() +
                "): its field is not a plan; solve again with a longer time_limit or the "
                "default method");
  }
}

Connectivity connectivityOf(int c) {
  if (c != 4 && c != 8) {
    throw InputError("connectivity = " + std::to_string(c) + ": must be 4 or 8");
  }
  return c == 4 ? Connectivity::Four : Connectivity::Eight;
}

}  // namespace

PathData tracePath(SolutionData& s, GridPoint start, double step) {
  const Cell c = cellOf(start);
  if (!s.problem.nodes.contains(c)) {
    throw InputError("start " + rowCol(start) + " is outside the " +
                     std::to_string(s.problem.height()) + " x " +
                     std::to_string(s.problem.width()) + " map (rows x cols)");
  }
  PathData out;
  if (s.problem.nodes[c] == Node::Obstacle) {
    out.status = "start-on-obstacle";
    out.reason = "start " + rowCol(start) + " is on an obstacle";
    out.points = {start};
    return out;
  }
  StreamlineOptions so;
  so.step = step;
  so.validate();
  StreamlineResult r = traceStreamline(s.problem, s.field, start, so);
  out.reached = r.reached();
  out.status = toString(r.status);
  out.reason = std::move(r.reason);
  out.points = std::move(r.points);
  const std::optional<double> res =
      s.map && s.map->map.geometry ? std::optional(s.map->map.geometry->resolution) : std::nullopt;
  out.metrics = measurePath(out.points, s.clearance(), res);
  return out;
}

void bindPaths(py::module_& m) {
  py::class_<PathData>(m, "Path", "A path: points (N, 2) as (row, col) floats in cells")
      .def_property_readonly("points", [](const PathData& p) { return pointsArray(p.points); })
      .def_readonly("reached", &PathData::reached)
      .def_readonly("status", &PathData::status)
      .def_readonly("reason", &PathData::reason)
      .def_property_readonly(
          "length", [](const PathData& p) { return p.metrics.length_cells; }, "cells")
      .def_property_readonly("length_m",
                             [](const PathData& p) -> py::object {
                               if (!p.metrics.length_m) return py::none();
                               return py::float_(*p.metrics.length_m);
                             })
      .def_property_readonly(
          "min_clearance", [](const PathData& p) { return p.metrics.min_clearance_cells; },
          "cells from the nearest obstacle cell centre")
      .def_property_readonly("mean_clearance",
                             [](const PathData& p) { return p.metrics.mean_clearance_cells; })
      .def_property_readonly(
          "turning", [](const PathData& p) { return p.metrics.turning_rad; },
          "radians, the sum of |heading change|")
      .def_property_readonly("expanded",
                             [](const PathData& p) -> py::object {
                               if (p.expanded < 0) return py::none();
                               return py::int_(p.expanded);
                             })
      .def_property_readonly(
          "cost",
          [](const PathData& p) -> py::object {
            if (p.cost < 0) return py::none();
            return py::float_(p.cost);
          },
          "A*: what it minimised, the length, or with costs NavFn's 50 + 0.8 c per cell in free "
          "steps; None for streamlines")
      .def("__repr__", [](const PathData& p) {
        char text[160];
        std::snprintf(text, sizeof text, "<hbvp.Path %s, %zu points, length %.1f cells>",
                      p.reached ? "reached" : ("not reached: " + p.status).c_str(), p.points.size(),
                      p.metrics.length_cells);
        return std::string(text);
      });

  auto solution = py::reinterpret_borrow<py::class_<SolutionData, SolutionPtr>>(m.attr("Solution"));
  solution
      .def(
          "trace",
          [](SolutionData& s, std::pair<double, double> start, double step) {
            requirePlan(s);
            const py::gil_scoped_release nogil;
            return tracePath(s, pointFrom(start), step);
          },
          py::arg("start"), py::arg("step") = 0.5,
          R"doc(The streamline from start = (row, col) to the goal (RK2 ascent on ln q, step in
cells). A start on an obstacle gives a Path with reached False and the reason; a start outside
the map raises ValueError; a solve that did not converge raises hbvp.Error.)doc")
      .def(
          "trace_many",
          [](SolutionData& s, const PointArray& starts, double step) {
            requirePlan(s);
            if (starts.ndim() != 2 || starts.shape(1) != 2) {
              throw py::type_error("starts: expected an (N, 2) array of (row, col) points");
            }
            const auto r = starts.unchecked<2>();
            std::vector<PathData> out(static_cast<std::size_t>(r.shape(0)));
            const py::gil_scoped_release nogil;
            for (py::ssize_t i = 0; i < r.shape(0); ++i) {
              out[static_cast<std::size_t>(i)] = tracePath(s, pointFrom({r(i, 0), r(i, 1)}), step);
            }
            return out;
          },
          py::arg("starts"), py::arg("step") = 0.5, "trace() from each row of starts (N, 2)");

  m.def(
      "_astar",
      [](const MapPtr& map, const CellArray& start, const CellArray& goal, int connectivity,
         double cost_weight) {
        const Connectivity conn = connectivityOf(connectivity);
        const std::vector<Cell> g = goalCells(*map, goal);
        const std::vector<Cell> s = cellsFrom(start);
        if (s.size() != 1 || g.size() != 1) throw py::type_error("expected one (row, col) cell");
        const std::string where =
            "start (" + std::to_string(s[0].y) + ", " + std::to_string(s[0].x) + ")";
        if (!map->map.cells.contains(s[0])) throw InputError(where + " is outside the map");
        const py::gil_scoped_release nogil;
        const Problem problem =
            makeProblem(map->map, g, problemOptions(*map, 0.0, {0, 1}, cost_weight));
        if (problem.nodes[s[0]] == Node::Obstacle) {
          throw InputError(where + " is inside an obstacle");
        }
        const SearchResult r = astar(problem, s[0], g[0], conn);
        PathData p;
        p.reached = r.found;
        p.status = r.found ? "reached" : "unreachable";
        if (!r.found) p.reason = "no path: the start is cut off from the goal";
        for (Cell c : r.cells) p.points.push_back(centre(c));
        p.metrics = measurePath(p.points, clearanceMap(problem));
        p.metrics.length_cells = r.length;  // the search's own length (octile or 4-connected)
        p.cost = r.cost;
        p.expanded = r.expanded;
        return p;
      },
      py::arg("map"), py::arg("start"), py::arg("goal"), py::arg("connectivity"),
      py::arg("cost_weight"));

  m.def(
      "_dijkstra",
      [](const MapPtr& map, const CellArray& goals, int connectivity, double cost_weight) {
        const Connectivity conn = connectivityOf(connectivity);
        const std::vector<Cell> cells = goalCells(*map, goals);
        Grid<double> d;
        {
          const py::gil_scoped_release nogil;
          d = dijkstraField(
              makeProblem(map->map, cells, problemOptions(*map, 0.0, {0, 1}, cost_weight)), conn);
        }
        return adoptGrid(std::move(d));
      },
      py::arg("map"), py::arg("goals"), py::arg("connectivity"), py::arg("cost_weight"));

  m.def(
      "_write_png",
      [](const std::string& file, const SolutionData& s, const std::vector<PointArray>& paths,
         int scale, bool arrows) {
        std::vector<io::RenderPath> drawn;
        for (std::size_t i = 0; i < paths.size(); ++i) {
          const auto r = paths[i].unchecked<2>();
          io::RenderPath rp;
          rp.rgb = io::pathColour(i);
          for (py::ssize_t k = 0; k < r.shape(0); ++k) rp.points.push_back({r(k, 1), r(k, 0)});
          drawn.push_back(std::move(rp));
        }
        io::RenderOptions ro;
        ro.scale = scale;
        ro.arrows = arrows;
        const py::gil_scoped_release nogil;
        if (s.map) {
          io::writeFieldPng(file, s.map->map, s.problem, s.field, drawn, ro);
        } else {
          io::writeFieldPng(file, s.problem, s.field, drawn, ro);
        }
      },
      py::arg("file"), py::arg("solution"), py::arg("paths"), py::arg("scale"), py::arg("arrows"));
}

}  // namespace hbvp::python
