// hbvp.explore: the frontier as the goals of one field, and the path to it.
#include <pybind11/stl.h>

#include "common.hpp"
#include "hbvp/error.hpp"
#include "hbvp/explore.hpp"

namespace hbvp::python {

void bindExplore(py::module_& m) {
  m.def(
      "_explore",
      [](const MapPtr& map, std::pair<double, double> start, int min_cluster_size, double epsilon,
         std::pair<double, double> direction, double cost_weight, const std::string& method,
         std::optional<double> tolerance, std::optional<double> time_limit,
         std::optional<int> threads) {
        // The start in numpy's terms before the library's (x, y) ones.
        const GridPoint sp = pointFrom(start);
        const Cell sc = cellOf(sp);
        const std::string where =
            "start (" + std::to_string(sc.y) + ", " + std::to_string(sc.x) + ")";
        if (!map->map.cells.contains(sc)) throw InputError(where + " is outside the map");
        if (map->map.cells[sc] != Occupancy::Free) {
          throw InputError(where + (map->map.cells[sc] == Occupancy::Unknown
                                        ? " is on an unknown cell"
                                        : " is inside an obstacle"));
        }
        ExploreOptions eo;
        eo.frontier.min_cluster_size = min_cluster_size;
        eo.problem = problemOptions(*map, epsilon, direction, cost_weight);
        eo.solver = solverOptions(method, false, tolerance, time_limit, threads, std::nullopt);
        auto s = std::make_shared<SolutionData>();
        Exploration e;
        PathData path;
        {
          const py::gil_scoped_release nogil;
          e = explore(map->map, pointFrom(start), eo);
          s->problem = std::move(e.problem);
          s->field = std::move(e.solution.field);
          s->report = std::move(e.solution.report);
          s->map = map;
          s->ready_ms = s->report.time_ms;
          // The path explore() traced, as a Path (tracePath's fields, without a second trace).
          path.reached = e.path.reached();
          path.status = toString(e.path.status);
          path.reason = std::move(e.path.reason);
          path.points = std::move(e.path.points);
          const std::optional<double> res =
              map->map.geometry ? std::optional(map->map.geometry->resolution) : std::nullopt;
          path.metrics = measurePath(path.points, s->clearance(), res);
        }
        rethrowIfInterrupted(s->report);
        py::list frontiers;
        for (const Frontier& f : e.frontiers) frontiers.append(cellsArray(f.cells));
        py::object target = py::none();
        if (e.target) target = py::make_tuple(e.target->y, e.target->x);
        py::object cluster = py::none();
        if (e.cluster) cluster = py::int_(*e.cluster);
        return py::make_tuple(s, path, target, cluster, frontiers);
      },
      py::arg("map"), py::arg("start"), py::arg("min_cluster_size"), py::arg("epsilon"),
      py::arg("direction"), py::arg("cost_weight"), py::arg("method"), py::arg("tolerance"),
      py::arg("time_limit"), py::arg("threads"));
}

}  // namespace hbvp::python
