#include "json/report_json.hpp"

#include <string>

namespace hbvp::json {

nlohmann::json toJson(const SolveReport& r) {
  nlohmann::json levels = nlohmann::json::array();
  nlohmann::json attempts = nlohmann::json::array();
  for (const SolveAttempt& t : r.attempts) {
    attempts.push_back({{"path", std::string(toString(t.path))},
                        {"warm", t.warm},
                        {"reason", std::string(toString(t.reason))},
                        {"kept", t.kept},
                        {"iterations", t.iterations},
                        {"max_relative_residual", t.max_relative_residual},
                        {"time_ms", t.time_ms},
                        {"why", t.why}});
  }
  for (const LevelReport& l : r.per_level) {
    levels.push_back({{"width", l.width},
                      {"height", l.height},
                      {"iterations", l.iterations},
                      {"residual", l.residual},
                      {"time_ms", l.time_ms}});
  }
  return {{"method", std::string(toString(r.method))},
          {"levels", r.levels},
          {"iterations", r.iterations},
          {"residual", r.residual},
          {"max_relative_residual", r.max_relative_residual},
          {"criterion", std::string(toString(r.criterion))},
          {"time_ms", r.time_ms},
          {"setup_ms", r.setup_ms},
          {"converged", r.converged()},
          {"reason", std::string(toString(r.reason))},
          {"path", std::string(toString(r.path))},
          {"attempts", attempts},
          {"local_relaxations", r.local_relaxations},
          {"warm_started", r.warm_started},
          {"threads", r.threads},
          {"box",
           {{"x", r.box.origin.x},
            {"y", r.box.origin.y},
            {"width", r.box.width},
            {"height", r.box.height}}},
          {"note", r.note},
          {"per_level", levels}};
}

nlohmann::json toJson(const ValidityReport& v) {
  nlohmann::json examples = nlohmann::json::array();
  for (Cell c : v.invalid_examples) examples.push_back(cellJson(c));
  return {{"reachable_cells", v.reachable_cells},
          {"valid_cells", v.valid_cells},
          {"valid_fraction", v.valid_fraction},
          {"invalid_examples", examples}};
}

nlohmann::json pathJson(GridPoint start, std::span<const GridPoint> points, bool reached,
                        const std::string& reason, const PathMetrics& m, const OccupancyMap& map,
                        bool with_points) {
  nlohmann::json j = {{"start", pointJson(start)},
                      {"reached", reached},
                      {"reason", reason},
                      {"length_cells", m.length_cells},
                      {"min_clearance_cells", m.min_clearance_cells},
                      {"mean_clearance_cells", m.mean_clearance_cells},
                      {"turning_rad", m.turning_rad},
                      {"max_curvature", m.max_curvature},
                      {"num_points", m.points}};
  if (m.length_m) j["length_m"] = *m.length_m;
  if (with_points) {
    nlohmann::json pts = nlohmann::json::array();
    for (GridPoint q : points) pts.push_back(pointJson(q));
    j["points"] = std::move(pts);
    if (map.geometry) {
      nlohmann::json world = nlohmann::json::array();
      for (GridPoint q : points) {
        const Point w = toWorld(*map.geometry, map.height(), q);
        world.push_back({w.x, w.y});
      }
      j["world_points"] = std::move(world);
    }
  }
  return j;
}

nlohmann::json cellJson(Cell c) {
  return nlohmann::json::array({c.x, c.y});
}

nlohmann::json pointJson(GridPoint p) {
  return nlohmann::json::array({p.x, p.y});
}

}  // namespace hbvp::json
