// plan_map MAP GOAL_X GOAL_Y START_X START_Y: reads a map (Moving AI .map, ROS .yaml, or an
// image), solves the potential field for the goal cell, traces the path from the start, and
// prints the solve's one-line report and the path's length. Exit 0 with a path, 1 when the
// solve or the path fails, 2 on bad input (one line on stderr).
#include <charconv>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include "hbvp/hbvp.hpp"

namespace {

int parseInt(std::string_view text, const char* what) {
  int v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    throw hbvp::InputError(std::string(what) + " '" + std::string(text) + "': expected an integer");
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: plan_map MAP GOAL_X GOAL_Y START_X START_Y\n");
    return 2;
  }
  try {
    const hbvp::OccupancyMap map = hbvp::io::readMap(argv[1]);
    const hbvp::Cell goal{parseInt(argv[2], "GOAL_X"), parseInt(argv[3], "GOAL_Y")};
    const hbvp::Cell start{parseInt(argv[4], "START_X"), parseInt(argv[5], "START_Y")};
    const hbvp::Problem problem = hbvp::makeProblem(map, {&goal, 1});  // checks the goal
    if (!problem.nodes.contains(start) || problem.nodes[start] == hbvp::Node::Obstacle) {
      throw hbvp::InputError("start (" + std::to_string(start.x) + "," + std::to_string(start.y) +
                             ") is outside the map or on an obstacle");
    }
    const hbvp::Solution solution = hbvp::solve(problem);
    std::printf("%s\n", solution.report.brief().c_str());
    if (!solution.report.converged()) return 1;  // a field that did not converge is no plan
    const hbvp::StreamlineResult path =
        hbvp::traceStreamline(problem, solution.field, hbvp::centre(start));
    if (!path.reached()) {
      std::fprintf(stderr, "plan_map: no path: %s\n", path.reason.c_str());
      return 1;
    }
    const hbvp::PathMetrics metrics =
        hbvp::measurePath(path.points, hbvp::clearanceMap(problem), std::nullopt);
    std::printf("path: %zu points, %.2f cells long\n", path.points.size(), metrics.length_cells);
    return 0;
  } catch (const hbvp::InputError& e) {
    std::fprintf(stderr, "plan_map: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // not the input's fault
    std::fprintf(stderr, "plan_map: error: %s\n", e.what());
    return 1;
  }
}
