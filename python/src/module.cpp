// hbvp._hbvp: the module, its exceptions and the conversions every binding file uses.
#include <chrono>

#include "common.hpp"
#include "hbvp/error.hpp"
#include "hbvp/version.hpp"

namespace hbvp::python {

MapPtr mapFrom(const OccupancyArray& occupancy) {
  const auto r = occupancy.unchecked<2>();
  auto data = std::make_shared<MapData>();
  OccupancyMap& map = data->map;
  map.cells = Grid<Occupancy>(static_cast<int>(r.shape(1)), static_cast<int>(r.shape(0)));
  Occupancy* out = map.cells.data();
  for (py::ssize_t y = 0; y < r.shape(0); ++y) {
    for (py::ssize_t x = 0; x < r.shape(1); ++x) {
      *out++ = r(y, x) != 0 ? Occupancy::Obstacle : Occupancy::Free;
    }
  }
  return data;
}

std::vector<Cell> goalCells(const MapData& m, const CellArray& cells) {
  std::vector<Cell> goals = cellsFrom(cells);
  if (goals.empty()) {
    if (m.map.goals.empty()) {
      throw InputError("goals: none given, and the map declares no goal cells");
    }
    return m.map.goals;
  }
  for (Cell g : goals) {
    const std::string where = "goal (" + std::to_string(g.y) + ", " + std::to_string(g.x) + ")";
    if (!m.map.cells.contains(g)) {
      throw InputError(where + " is outside the " + std::to_string(m.map.height()) + " x " +
                       std::to_string(m.map.width()) + " map");
    }
    const Occupancy o = m.map.cells[g];
    if (o == Occupancy::Obstacle) throw InputError(where + " is inside an obstacle");
    if (o == Occupancy::Unknown && m.unknown == UnknownPolicy::Obstacle) {
      throw InputError(where + " is on an unknown cell (planned as an obstacle)");
    }
  }
  return goals;
}

std::vector<Cell> cellsFrom(const CellArray& cells) {
  const auto r = cells.unchecked<2>();
  std::vector<Cell> out;
  out.reserve(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    out.push_back({static_cast<int>(r(i, 1)), static_cast<int>(r(i, 0))});
  }
  return out;
}

GridPoint pointFrom(const std::pair<double, double>& row_col) {
  return {row_col.second, row_col.first};
}

py::array_t<double> pointsArray(const std::vector<GridPoint>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  double* p = out.mutable_data();
  for (const GridPoint& q : points) {
    *p++ = q.y;
    *p++ = q.x;
  }
  return out;
}

py::array_t<std::int64_t> cellsArray(const std::vector<Cell>& cells) {
  py::array_t<std::int64_t> out({static_cast<py::ssize_t>(cells.size()), py::ssize_t{2}});
  std::int64_t* p = out.mutable_data();
  for (const Cell& c : cells) {
    *p++ = c.y;
    *p++ = c.x;
  }
  return out;
}

py::array_t<double> adoptGrid(Grid<double>&& grid) {
  auto* owned = new std::vector<double>(std::move(grid.values()));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({grid.height(), grid.width()}, owned->data(), free_when_done);
}

std::function<bool()> signalPoll() {
  using Clock = std::chrono::steady_clock;
  auto last = std::make_shared<Clock::time_point>(Clock::now());
  return [last] {
    const Clock::time_point now = Clock::now();
    if (now - *last < std::chrono::milliseconds(20)) return false;
    *last = now;
    const py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  };
}

void rethrowIfInterrupted(const SolveReport& report) {
  if (report.reason != StopReason::Interrupted) return;
  if (PyErr_Occurred() != nullptr) throw py::error_already_set();
  throw py::value_error("the solve was interrupted");  // no signal pending: cannot happen
}

}  // namespace hbvp::python

PYBIND11_MODULE(_hbvp, m) {
  namespace py = pybind11;
  using namespace hbvp::python;
  m.doc() = "hbvp: path planning with potential fields solved as boundary value problems";
  m.attr("__version__") = std::string(hbvp::version());
  // Other library errors (a file that cannot be written) are hbvp.Error, a RuntimeError. Bad
  // input (InputError, derived from Error) is a ValueError with the library's one-line
  // message; translators registered later are tried first.
  py::register_exception<hbvp::Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hbvp::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  bindMaps(m);
  bindSolve(m);
  bindPaths(m);
  bindReplan(m);
  bindExplore(m);
}
