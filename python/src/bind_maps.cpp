// hbvp.Map and hbvp.read_map: a map file as numpy masks, with its metric geometry.
#include <pybind11/stl.h>

#include <cmath>

#include "common.hpp"
#include "hbvp/costs.hpp"
#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"

namespace hbvp::python {
namespace {

py::array_t<bool> maskOf(const OccupancyMap& map, bool (*pick)(Occupancy, UnknownPolicy),
                         UnknownPolicy policy) {
  py::array_t<bool> out({map.height(), map.width()});
  bool* p = out.mutable_data();
  for (Occupancy o : map.cells.values()) *p++ = pick(o, policy);
  return out;
}

const MapGeometry& geometryOf(const MapData& m) {
  if (!m.map.geometry) {
    throw InputError("the map has no metric geometry (a ROS map_server YAML has one)");
  }
  return *m.map.geometry;
}

// (N, 2) rows of (a, b) through `f`, as an (N, 2) array of the results' (first, second).
template <class F>
py::array_t<double> mapPoints(const PointArray& in, F&& f) {
  const auto r = in.unchecked<2>();
  py::array_t<double> out({r.shape(0), py::ssize_t{2}});
  auto w = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    const std::pair<double, double> v = f(r(i, 0), r(i, 1));
    w(i, 0) = v.first;
    w(i, 1) = v.second;
  }
  return out;
}

}  // namespace

void bindMaps(py::module_& m) {
  py::class_<MapData, MapPtr>(m, "Map", R"doc(
A map as read from a file. Arrays are indexed [row, col]; row 0 is the file's first row (the
top of the picture), so cell (row, col) is the CLI's X,Y = col,row.)doc")
      .def_property_readonly(
          "occupancy",
          [](const MapData& d) {
            return maskOf(
                d.map,
                [](Occupancy o, UnknownPolicy p) {
                  return o == Occupancy::Obstacle ||
                         (o == Occupancy::Unknown && p == UnknownPolicy::Obstacle);
                },
                d.unknown);
          },
          "(H, W) bool: True where the planner sees an obstacle (unknown cells too, with "
          "unknown='obstacle')")
      .def_property_readonly(
          "unknown",
          [](const MapData& d) {
            return maskOf(
                d.map, [](Occupancy o, UnknownPolicy) { return o == Occupancy::Unknown; },
                d.unknown);
          },
          "(H, W) bool: True where the file says unknown")
      .def_property_readonly(
          "goals",
          [](const MapData& d) {
            py::array_t<bool> out({d.map.height(), d.map.width()});
            std::fill_n(out.mutable_data(), out.size(), false);
            auto w = out.mutable_unchecked<2>();
            for (Cell c : d.map.goals) w(c.y, c.x) = true;
            return out;
          },
          "(H, W) bool: the goal cells the map declares (goal pixels); none for most formats")
      .def_property_readonly(
          "costs",
          [](const MapData& d) {
            if (d.map.costs.empty()) {
              py::array_t<std::uint8_t> zeros({d.map.height(), d.map.width()});
              std::fill_n(zeros.mutable_data(), zeros.size(), std::uint8_t{0});
              return zeros;
            }
            return gridArray(d.map.costs);
          },
          "(H, W) uint8: each cell's traversal cost, nav2's 0 (free) to 252; 0 where the map "
          "has none")
      .def_property_readonly(
          "shape", [](const MapData& d) { return py::make_tuple(d.map.height(), d.map.width()); })
      .def_property_readonly(
          "resolution",
          [](const MapData& d) -> py::object {
            if (!d.map.geometry) return py::none();
            return py::float_(d.map.geometry->resolution);
          },
          "metres per cell, or None where the file has no geometry")
      .def_property_readonly(
          "origin",
          [](const MapData& d) -> py::object {
            if (!d.map.geometry) return py::none();
            const Pose2& o = d.map.geometry->origin;
            return py::make_tuple(o.x, o.y, o.yaw);
          },
          "(x, y, yaw) of the lower-left corner in metres and radians (map_server), or None")
      .def_property_readonly("unknown_policy",
                             [](const MapData& d) {
                               return d.unknown == UnknownPolicy::Obstacle ? "obstacle" : "free";
                             })
      .def(
          "_to_world",
          [](const MapData& d, const PointArray& rc) {
            const MapGeometry& g = geometryOf(d);
            return mapPoints(rc, [&](double row, double col) {
              const Point p = toWorld(g, d.map.height(), {col, row});
              return std::pair{p.x, p.y};
            });
          },
          py::arg("points"))
      .def(
          "_to_cells",
          [](const MapData& d, const PointArray& xy) {
            const MapGeometry& g = geometryOf(d);
            return mapPoints(xy, [&](double x, double y) {
              const GridPoint p = toGrid(g, d.map.height(), {x, y});
              return std::pair{p.y, p.x};
            });
          },
          py::arg("points"))
      .def("__repr__", [](const MapData& d) {
        return "<hbvp.Map " + std::to_string(d.map.height()) + " x " +
               std::to_string(d.map.width()) + " (rows x cols), " +
               std::to_string(d.map.goals.size()) + " goal cells>";
      });

  m.def(
      "_map_from_array", [](const OccupancyArray& occupancy) { return mapFrom(occupancy); },
      py::arg("occupancy"));

  m.def(
      "_with_costs",
      [](const MapPtr& map, const CostArray& costs) {
        auto d = std::make_shared<MapData>(*map);
        const auto r = costs.unchecked<2>();
        Grid<std::uint8_t> layer(static_cast<int>(r.shape(1)), static_cast<int>(r.shape(0)));
        std::copy_n(costs.data(), layer.size(), layer.values().begin());
        layCosts(d->map, layer);
        return MapPtr(std::move(d));
      },
      py::arg("map"), py::arg("costs"));

  m.def(
      "_inflated",
      [](const MapPtr& map, double radius, double factor, double inscribed) {
        auto d = std::make_shared<MapData>(*map);
        const InflationOptions o{radius, factor, inscribed};
        const py::gil_scoped_release nogil;
        inflate(d->map, o);
        return MapPtr(std::move(d));
      },
      py::arg("map"), py::arg("inflation_radius"), py::arg("cost_scaling_factor"),
      py::arg("inscribed_radius"));

  m.def(
      "_read_map",
      [](const std::string& path, const std::string& unknown, std::optional<int> goal_value,
         bool costmap) {
        auto d = std::make_shared<MapData>();
        if (unknown != "obstacle" && unknown != "free") {
          throw InputError("unknown = '" + unknown + "': must be 'obstacle' or 'free'");
        }
        d->unknown = unknown == "free" ? UnknownPolicy::Free : UnknownPolicy::Obstacle;
        io::MapReadOptions o;
        o.goal_value = goal_value;
        o.validate();
        const py::gil_scoped_release nogil;
        d->map = costmap ? io::readCostmap(path) : io::readMap(path, o);
        return MapPtr(std::move(d));
      },
      py::arg("path"), py::arg("unknown"), py::arg("goal_value"), py::arg("costmap"));
}

}  // namespace hbvp::python
