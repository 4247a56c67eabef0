#pragma once
// The planner behind `hbvp serve`: one map, its goals, a Replanner, and the fields the viewer
// draws, with one handler per API request. Requests and responses are JSON text (fields are
// binary), so the HTTP layer (http_server.cpp) only routes, and the tests call the handlers
// without a network. Coordinates are the CLI's (x, y) cells.
//
// Concurrency: requests that change the problem (new goals or settings, edits) solve one at a
// time (solve_mutex_); every other request reads the last published snapshot (a shared_ptr
// swapped under a short lock), so a slow solve never blocks GETs, nor plans that only trace.
// Events (anytime levels, replans) go to every listener in order.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/replan.hpp"
#include "hbvp/solve_options.hpp"

namespace hbvp::server {

/// Limits and defaults of the service. validate() names the field, the value and the rule.
struct ServiceOptions {
  int max_starts = 64;                                // per plan request
  int max_goals = 64;                                 // per plan request
  int max_rects = 4096;                               // per edit request
  double time_limit_s = 30.0;                         // per solve (a GS solve for show stops there)
  int threads = 0;                                    // of each solve; 0 = all hardware threads
  std::size_t max_events = 256;                       // events kept for listeners that fall behind
  UnknownPolicy unknown = UnknownPolicy::Obstacle;    // how the map's unknown cells are planned
  double cost_weight = ProblemOptions{}.cost_weight;  // where the map has costs
  void validate() const;
};

/// A response: status, body and content type, and extra headers (binary fields' sizes).
struct Response {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;
};

/// An event for /api/events (Server-Sent Events): "level" or "replan", JSON data.
struct Event {
  std::uint64_t id = 0;
  std::string type;
  std::string data;
};

/// A {"error": message} response.
Response errorResponse(int status, const std::string& message);

class PlannerService {
 public:
  /// Solves the map for `goals` (empty: the map's own). Throws InputError for bad goals or
  /// options.
  PlannerService(OccupancyMap map, std::vector<Cell> goals, ServiceOptions options = {});
  ~PlannerService();
  PlannerService(const PlannerService&) = delete;
  PlannerService& operator=(const PlannerService&) = delete;

  /// GET /api/map: {"width", "height", "resolution", "origin", "goals"}.
  Response mapInfo() const;
  /// GET /api/occupancy: uint8 per cell, row-major: 0 free, 1 obstacle, 2 unknown.
  Response occupancy() const;
  /// GET /api/field[?level=k]: ln q as float32, row-major, little-endian (-inf at obstacles
  /// and cut-off cells); headers X-Hbvp-Width, -Height, -Level, -Scale, -Version. Without a
  /// level: the last complete field of the map itself; level k: the anytime level k of the
  /// last goal change (404 until it is ready).
  Response field(std::optional<int> level) const;
  /// POST /api/plan {"goals", "starts", "epsilon", "direction", "method", "astar"}: the JSON of
  /// `hbvp plan --json` (its "solve" and "paths"), plus "astar" paths when asked.
  Response plan(const std::string& body);
  /// POST /api/edit {"set": "obstacle"|"free", "rects": [[x0, y0, x1, y1], ...]} (inclusive
  /// corners): the replan step's report, as `hbvp replan --json`'s steps.
  Response edit(const std::string& body);

  /// Events with an id above `after`, waiting up to `wait` for one; empty on timeout or stop.
  std::vector<Event> eventsAfter(std::uint64_t after, std::chrono::milliseconds wait) const;
  /// Wakes every listener for good (server shutdown).
  void stop();
  bool stopped() const;

 private:
  struct LevelImage;
  struct Settings;
  struct Plan;
  struct Snapshot;
  struct PlanRequest;
  PlanRequest parsePlan(const std::string& body) const;
  std::vector<CellEdit> parseEdit(const std::string& body) const;
  Response applyEdits(const std::vector<CellEdit>& edits, std::uint64_t requests);
  Response trace(const Plan& plan, const PlanRequest& request) const;
  std::shared_ptr<const Snapshot> current() const;
  std::shared_ptr<const Plan> currentPlan(const Settings& settings) const;
  void solveFor(const std::vector<Cell>& goals, const Settings& settings);
  void publish(std::shared_ptr<const Snapshot> snapshot);
  void emit(std::string type, std::string data);

  const ServiceOptions options_;
  OccupancyMap map_;  // as read: unknown cells stay unknown

  std::mutex solve_mutex_;  // one plan or edit at a time
  std::unique_ptr<Settings> settings_;
  std::optional<Replanner> replanner_;
  Response last_edit_;  // the answer of the last edit step (solve_mutex_)

  std::mutex pending_mutex_;  // edits waiting for the solve lock, in arrival order
  std::vector<CellEdit> pending_;
  std::uint64_t tickets_ = 0;  // edit requests so far
  std::uint64_t applied_ = 0;  // of them, applied (solve_mutex_ and pending_mutex_)

  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const Snapshot> snapshot_;

  mutable std::mutex event_mutex_;
  mutable std::condition_variable event_cv_;
  std::deque<Event> events_;
  std::uint64_t next_event_ = 1;
  bool stopped_ = false;
};

}  // namespace hbvp::server
