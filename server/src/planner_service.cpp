#include "planner_service.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "hbvp/anytime.hpp"
#include "hbvp/error.hpp"
#include "hbvp/path.hpp"
#include "hbvp/search.hpp"
#include "json/report_json.hpp"

namespace hbvp::server {

using Json = nlohmann::json;

void ServiceOptions::validate() const {
  auto positive = [](const char* name, long long v) {
    if (v < 1) {
      throw InputError(std::string("serve.") + name + " = " + std::to_string(v) + ": must be >= 1");
    }
  };
  positive("max_starts", max_starts);
  positive("max_goals", max_goals);
  positive("max_rects", max_rects);
  positive("max_events", static_cast<long long>(max_events));
  if (!(time_limit_s > 0.0) || !std::isfinite(time_limit_s)) {
    throw InputError("serve.time_limit_s: must be a finite number > 0");
  }
  if (threads < 0)
    throw InputError("serve.threads = " + std::to_string(threads) + ": must be >= 0");
}

Response errorResponse(int status, const std::string& message) {
  // The message may quote the request, which need not be UTF-8: replace what is not.
  return {status,
          Json{{"error", message}}.dump(-1, ' ', false, Json::error_handler_t::replace),
          "application/json",
          {}};
}

// One field the viewer can draw: ln q as float32, and where it came from.
struct PlannerService::LevelImage {
  int level = 0;
  int scale = 1;
  int width = 0;
  int height = 0;
  double ready_ms = 0.0;
  bool converged = false;
  std::vector<float> log_q;
};

// What a plan request may change; a change re-solves.
struct PlannerService::Settings {
  double epsilon = 0.0;
  Vec2 direction{1.0, 0.0};
  Method method = Method::Hbvp;
  friend bool operator==(const Settings&, const Settings&) = default;
};

// The plan of the last complete solve, which plan requests trace on without the solve lock.
struct PlannerService::Plan {
  Problem problem;
  Field field;
  SolveReport report;
  std::vector<Cell> goals;
  Settings settings;
  /// Clearance of every cell (path metrics), computed on the first request that needs it.
  const Grid<double>& clearance() const {
    std::call_once(once_, [this] { clearance_ = clearanceMap(problem); });
    return clearance_;
  }

 private:
  mutable std::once_flag once_;
  mutable Grid<double> clearance_;
};

// What GET and plan requests read: replaced whole, never changed once published.
struct PlannerService::Snapshot {
  std::uint64_t version = 0;
  std::shared_ptr<const LevelImage> fine;                  // the last complete field
  std::vector<std::shared_ptr<const LevelImage>> levels;   // the last goal change's, by level
  std::shared_ptr<const std::vector<std::uint8_t>> cells;  // 0 free, 1 obstacle, 2 unknown
  std::shared_ptr<const Plan> plan;                        // the last complete solve
};

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::shared_ptr<const std::vector<std::uint8_t>> cellBytes(const OccupancyMap& map) {
  auto out = std::make_shared<std::vector<std::uint8_t>>(map.cells.size());
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    out->at(i) = static_cast<std::uint8_t>(map.cells.values()[i]);
  }
  return out;
}

// Request parsing: every error names the field and what was expected (400).
Json parseObject(const std::string& body) {
  Json j;
  try {
    j = Json::parse(body);
  } catch (const Json::parse_error& e) {
    throw InputError(std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError("the request must be a JSON object");
  return j;
}

void onlyKeys(const Json& j, std::initializer_list<const char*> keys) {
  for (const auto& [k, v] : j.items()) {
    if (std::none_of(keys.begin(), keys.end(), [&](const char* a) { return k == a; })) {
      throw InputError("unknown field '" + k + "'");
    }
  }
}

double number(const Json& v, const std::string& what) {
  if (!v.is_number()) throw InputError(what + ": expected a number, got " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(what + ": must be finite");
  return d;
}

// [x, y] integers inside the map.
Cell cellIn(const Json& v, const std::string& what, const OccupancyMap& map) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer()) {
    throw InputError(what + ": expected [x, y] integer cells, got " + v.dump().substr(0, 80));
  }
  const long long x = v[0].get<long long>(), y = v[1].get<long long>();
  if (x < 0 || y < 0 || x >= map.width() || y >= map.height()) {
    throw InputError(what + " (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") is outside the " + std::to_string(map.width()) + " x " +
                     std::to_string(map.height()) + " map");
  }
  return {static_cast<int>(x), static_cast<int>(y)};
}

const Json& arrayOf(const Json& j, const char* key, std::size_t at_most) {
  const Json& a = j.at(key);
  if (!a.is_array()) throw InputError(std::string(key) + ": expected an array");
  if (a.size() > at_most) {
    throw InputError(std::string(key) + ": " + std::to_string(a.size()) + " given, at most " +
                     std::to_string(at_most));
  }
  return a;
}

SolverOptions solverOptions(Method method, const ServiceOptions& o) {
  SolverOptions so;
  so.method = method;
  if (method == Method::Gs || method == Method::GsRedBlack || method == Method::Sor) {
    so.criterion = StopCriterion::UpdateMaxNorm;  // as the CLI: the paper's rule
    so.tolerance = 1e-3;
  }
  so.time_limit_s = o.time_limit_s;
  so.threads = o.threads;
  return so;
}

}  // namespace

PlannerService::PlannerService(OccupancyMap map, std::vector<Cell> goals, ServiceOptions options)
    : options_(std::move(options)), map_(std::move(map)), settings_(std::make_unique<Settings>()) {
  options_.validate();
  if (goals.empty()) goals = map_.goals;
  auto first = std::make_shared<Snapshot>();
  first->cells = cellBytes(map_);
  snapshot_ = first;
  const std::lock_guard<std::mutex> lock(solve_mutex_);
  solveFor(goals, *settings_);
}

PlannerService::~PlannerService() {
  stop();
}

void PlannerService::publish(std::shared_ptr<const Snapshot> s) {
  const std::lock_guard<std::mutex> lock(snapshot_mutex_);
  snapshot_ = std::move(s);
}

void PlannerService::emit(std::string type, std::string data) {
  {
    const std::lock_guard<std::mutex> lock(event_mutex_);
    events_.push_back({next_event_++, std::move(type), std::move(data)});
    while (events_.size() > options_.max_events) events_.pop_front();
  }
  event_cv_.notify_all();
}

std::vector<Event> PlannerService::eventsAfter(std::uint64_t after,
                                               std::chrono::milliseconds wait) const {
  std::unique_lock<std::mutex> lock(event_mutex_);
  event_cv_.wait_for(lock, wait,
                     [&] { return stopped_ || (!events_.empty() && events_.back().id > after); });
  std::vector<Event> out;
  for (const Event& e : events_) {
    if (e.id > after) out.push_back(e);
  }
  return out;
}

void PlannerService::stop() {
  {
    const std::lock_guard<std::mutex> lock(event_mutex_);
    stopped_ = true;
  }
  event_cv_.notify_all();
}

bool PlannerService::stopped() const {
  const std::lock_guard<std::mutex> lock(event_mutex_);
  return stopped_;
}

// A new goal or new settings: the coarse levels of the anytime pyramid first, each published
// and announced as it is ready (paper, Sec. III-IV), then the map itself, warm from the last
// field where only the goals moved. Called with solve_mutex_ held.
void PlannerService::solveFor(const std::vector<Cell>& goals, const Settings& settings) {
  const auto t0 = Clock::now();
  ProblemOptions po;
  po.unknown = options_.unknown;
  po.cost_weight = options_.cost_weight;
  po.perturbation.epsilon = settings.epsilon;
  po.perturbation.direction = settings.direction;
  // A copy: a new Replanner below replaces the one that holds the edited map.
  const OccupancyMap map = replanner_ ? replanner_->map() : map_;
  const Problem fine = makeProblem(map, goals, po);  // InputError for a bad goal: 400
  const SolverOptions so = solverOptions(settings.method, options_);

  const std::shared_ptr<const Snapshot> before = current();
  auto growing = std::make_shared<Snapshot>(*before);
  growing->version = before->version + 1;
  growing->levels.clear();
  auto add = [&](int level, int scale, const Field& f, const SolveReport& r) {
    auto image = std::make_shared<LevelImage>();
    image->level = level;
    image->scale = scale;
    image->width = f.width();
    image->height = f.height();
    image->ready_ms = msSince(t0);
    image->converged = r.converged();
    image->log_q.assign(f.log_q.values().begin(), f.log_q.values().end());
    auto next = std::make_shared<Snapshot>(*growing);
    next->levels.push_back(image);
    if (level == 0) {
      next->fine = image;
      next->plan = currentPlan(settings);
    }
    growing = next;
    publish(growing);
    emit("level", Json{{"level", level},
                       {"scale", scale},
                       {"width", image->width},
                       {"height", image->height},
                       {"ready_ms", image->ready_ms},
                       {"converged", image->converged},
                       {"version", growing->version}}
                      .dump());
  };
  constexpr int kMinSide = 16;
  if (std::min(fine.width(), fine.height()) >= 4 * kMinSide) {
    AnytimeOptions ao;
    ao.solver = so;
    ao.min_side = kMinSide;
    // The pyramid of the half-size map is the map's own without its finest level.
    solveAnytime(coarsenProblem(fine, 2), ao, [&](const LevelField& lf) {
      add(lf.level + 1, lf.scale * 2, lf.field, lf.report);
    });
  }
  if (replanner_ && settings == *settings_) {
    replanner_->moveGoals(goals);
  } else {
    replanner_.emplace(map, goals, po, so);
    *settings_ = settings;
  }
  add(0, 1, replanner_->field(), replanner_->lastReport());
}

Response PlannerService::mapInfo() const {
  const std::shared_ptr<const Snapshot> s = current();
  Json goals = Json::array();
  for (Cell g : s->plan->goals) goals.push_back(Json::array({g.x, g.y}));
  Json j = {{"width", map_.width()}, {"height", map_.height()}, {"goals", goals},
            {"resolution", nullptr}, {"origin", nullptr},       {"version", s->version}};
  if (map_.geometry) {
    j["resolution"] = map_.geometry->resolution;
    j["origin"] = {map_.geometry->origin.x, map_.geometry->origin.y, map_.geometry->origin.yaw};
  }
  return {200, j.dump(), "application/json", {}};
}

Response PlannerService::occupancy() const {
  const std::shared_ptr<const Snapshot> s = current();
  Response r{200, std::string(s->cells->begin(), s->cells->end()), "application/octet-stream", {}};
  r.headers = {{"X-Hbvp-Width", std::to_string(map_.width())},
               {"X-Hbvp-Height", std::to_string(map_.height())},
               {"X-Hbvp-Version", std::to_string(s->version)}};
  return r;
}

Response PlannerService::field(std::optional<int> level) const {
  const std::shared_ptr<const Snapshot> s = current();
  std::shared_ptr<const LevelImage> image = s->fine;
  if (level) {
    image = nullptr;
    for (const auto& l : s->levels) {
      if (l->level == *level) image = l;
    }
    if (!image) {
      return errorResponse(404, "level " + std::to_string(*level) + " is not ready");
    }
  }
  if (!image) return errorResponse(404, "no field yet");
  Response r{
      200, std::string(image->log_q.size() * sizeof(float), '\0'), "application/octet-stream", {}};
  std::memcpy(r.body.data(), image->log_q.data(), r.body.size());
  r.headers = {{"X-Hbvp-Width", std::to_string(image->width)},
               {"X-Hbvp-Height", std::to_string(image->height)},
               {"X-Hbvp-Level", std::to_string(image->level)},
               {"X-Hbvp-Scale", std::to_string(image->scale)},
               {"X-Hbvp-Version", std::to_string(s->version)},
               {"X-Hbvp-Ready-Ms", std::to_string(image->ready_ms)}};
  return r;
}

std::shared_ptr<const PlannerService::Snapshot> PlannerService::current() const {
  const std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

std::shared_ptr<const PlannerService::Plan> PlannerService::currentPlan(
    const Settings& settings) const {
  auto p = std::make_shared<Plan>();
  p->problem = replanner_->problem();
  p->field = replanner_->field();
  p->report = replanner_->lastReport();
  p->goals = replanner_->goals();
  p->settings = settings;
  return p;
}

// A plan request, checked against the map's size; goals on obstacles are refused by the solve.
struct PlannerService::PlanRequest {
  std::optional<std::vector<Cell>> goals;
  std::vector<GridPoint> starts;
  std::optional<double> epsilon;
  std::optional<Vec2> direction;
  std::optional<Method> method;
  bool astar = false;

  Settings over(const Settings& s) const {
    Settings out = s;
    if (epsilon) out.epsilon = *epsilon;
    if (direction) out.direction = *direction;
    if (method) out.method = *method;
    return out;
  }
  bool changes(const Plan& p) const {
    return (goals && *goals != p.goals) || !(over(p.settings) == p.settings);
  }
};

PlannerService::PlanRequest PlannerService::parsePlan(const std::string& body) const {
  const Json j = parseObject(body);
  onlyKeys(j, {"goals", "starts", "epsilon", "direction", "method", "astar"});
  PlanRequest r;
  if (j.contains("goals")) {
    const Json& g = arrayOf(j, "goals", static_cast<std::size_t>(options_.max_goals));
    if (g.empty()) throw InputError("goals: at least one goal cell");
    r.goals.emplace();
    for (std::size_t i = 0; i < g.size(); ++i) {
      r.goals->push_back(cellIn(g[i], "goals[" + std::to_string(i) + "]", map_));
    }
  }
  if (j.contains("starts")) {
    const Json& s = arrayOf(j, "starts", static_cast<std::size_t>(options_.max_starts));
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string what = "starts[" + std::to_string(i) + "]";
      if (!s[i].is_array() || s[i].size() != 2) throw InputError(what + ": expected [x, y]");
      const GridPoint p{number(s[i][0], what), number(s[i][1], what)};
      if (!map_.cells.contains(cellOf(p))) throw InputError(what + " is outside the map");
      r.starts.push_back(p);
    }
  }
  if (j.contains("epsilon")) r.epsilon = number(j["epsilon"], "epsilon");
  if (j.contains("direction")) {
    const Json& d = j["direction"];
    if (!d.is_array() || d.size() != 2) throw InputError("direction: expected [vx, vy]");
    r.direction = Vec2{number(d[0], "direction"), number(d[1], "direction")};
  }
  if (j.contains("method")) {
    if (!j["method"].is_string()) throw InputError("method: expected a string");
    r.method = parseMethod(j["method"].get<std::string>());
  }
  if (j.contains("astar")) {
    if (!j["astar"].is_boolean()) throw InputError("astar: expected true or false");
    r.astar = j["astar"].get<bool>();
  }
  return r;
}

Response PlannerService::plan(const std::string& body) {
  try {
    const PlanRequest req = parsePlan(body);
    // A request that changes nothing traces on the last field without waiting for a solve.
    if (req.changes(*current()->plan)) {
      const std::lock_guard<std::mutex> lock(solve_mutex_);
      const Plan& p = *current()->plan;  // again, under the lock: another may have solved it
      if (req.changes(p)) solveFor(req.goals.value_or(p.goals), req.over(p.settings));
    }
    return trace(*current()->plan, req);
  } catch (const InputError& e) {
    return errorResponse(400, e.what());
  } catch (const Json::exception& e) {
    return errorResponse(400, std::string("bad request: ") + e.what());
  }
}

Response PlannerService::trace(const Plan& plan, const PlanRequest& req) const {
  const SolveReport& report = plan.report;
  Json out = {{"solve", hbvp::json::toJson(report)}, {"paths", Json::array()}};
  if (!report.converged()) {
    out["warning"] = std::string(toString(report.method)) + " did not converge (" +
                     std::string(toString(report.reason)) + "): its field is not a plan";
    return {200, out.dump(), "application/json", {}};
  }
  const std::optional<double> res =
      map_.geometry ? std::optional(map_.geometry->resolution) : std::nullopt;
  Json astar_out = Json::array();
  for (GridPoint s : req.starts) {
    const Cell c = cellOf(s);
    if (plan.problem.nodes[c] == Node::Obstacle) {
      char where[64];
      std::snprintf(where, sizeof where, "start (%g, %g) is on an obstacle", s.x, s.y);
      out["paths"].push_back(hbvp::json::pathJson(s, {}, false, where, PathMetrics{}, map_));
      astar_out.push_back(nullptr);
      continue;
    }
    const StreamlineResult r = traceStreamline(plan.problem, plan.field, s);
    const PathMetrics m = measurePath(r.points, plan.clearance(), res);
    out["paths"].push_back(hbvp::json::pathJson(s, r.points, r.reached(), r.reason, m, map_));
    if (req.astar) {
      const SearchResult a = astar(plan.problem, c, Connectivity::Eight);
      Json pts = Json::array();
      for (Cell q : a.cells) pts.push_back(hbvp::json::cellJson(q));
      astar_out.push_back({{"found", a.found}, {"length_cells", a.length}, {"points", pts}});
    }
  }
  if (req.astar) out["astar"] = std::move(astar_out);
  return {200, out.dump(), "application/json", {}};
}

std::vector<CellEdit> PlannerService::parseEdit(const std::string& body) const {
  const Json j = parseObject(body);
  onlyKeys(j, {"set", "rects"});
  if (!j.contains("set") || !j["set"].is_string()) {
    throw InputError("set: expected \"obstacle\" or \"free\"");
  }
  const std::string set = j["set"].get<std::string>();
  if (set != "obstacle" && set != "free") {
    throw InputError("set = '" + set + "': must be \"obstacle\" or \"free\"");
  }
  if (!j.contains("rects")) throw InputError("rects: missing");
  const Json& rects = arrayOf(j, "rects", static_cast<std::size_t>(options_.max_rects));
  std::vector<CellEdit> edits;
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const std::string what = "rects[" + std::to_string(i) + "]";
    const Json& r = rects[i];
    if (!r.is_array() || r.size() != 4) throw InputError(what + ": expected [x0, y0, x1, y1]");
    const Cell a = cellIn(Json::array({r[0], r[1]}), what, map_);
    const Cell b = cellIn(Json::array({r[2], r[3]}), what, map_);
    if (a.x > b.x || a.y > b.y) throw InputError(what + ": x0 <= x1 and y0 <= y1 must hold");
    edits.push_back({set == "obstacle" ? EditKind::Obstacle : EditKind::Free, a, b});
  }
  return edits;
}

// Edits are serialised, and those that wait while another solves are applied together, in
// the order they came, by whichever of them runs next: one warm re-solve for all, whose
// report every one of them gets (a new edit supersedes a pending one's solve).
Response PlannerService::edit(const std::string& body) {
  std::uint64_t ticket = 0;
  try {
    std::vector<CellEdit> mine = parseEdit(body);
    const std::lock_guard<std::mutex> plock(pending_mutex_);
    pending_.insert(pending_.end(), mine.begin(), mine.end());
    ticket = ++tickets_;
  } catch (const InputError& e) {
    return errorResponse(400, e.what());
  } catch (const Json::exception& e) {
    return errorResponse(400, std::string("bad request: ") + e.what());
  }
  const std::lock_guard<std::mutex> lock(solve_mutex_);
  if (applied_ >= ticket) return last_edit_;  // a later request applied it
  std::vector<CellEdit> edits;
  std::uint64_t requests = 0;
  {
    const std::lock_guard<std::mutex> plock(pending_mutex_);
    edits = std::move(pending_);
    pending_.clear();
    requests = tickets_ - applied_;
    applied_ = tickets_;
  }
  last_edit_ = applyEdits(edits, requests);
  return last_edit_;
}

// Called with solve_mutex_ held.
Response PlannerService::applyEdits(const std::vector<CellEdit>& edits, std::uint64_t requests) {
  try {
    const ReplanReport step = replanner_->apply(edits);  // InputError (no goal left): 400
    const ValidityReport v =
        checkValidity(replanner_->problem(), replanner_->field(), options_.threads);
    Json out = {{"solve", hbvp::json::toJson(step.solve)},
                {"reachable_cells", v.reachable_cells},
                {"valid_cells", v.valid_cells},
                {"valid_fraction", v.valid_fraction},
                {"edits", edits.size()},
                {"requests", requests},
                {"cells_changed", step.cells_changed},
                {"warm", step.warm},
                {"time_ms", step.time_ms}};
    const std::shared_ptr<const Snapshot> before = current();
    auto next = std::make_shared<Snapshot>(*before);
    next->version = before->version + 1;
    auto image = std::make_shared<LevelImage>();
    const Field& f = replanner_->field();
    image->width = f.width();
    image->height = f.height();
    image->ready_ms = step.time_ms;
    image->converged = step.solve.converged();
    image->log_q.assign(f.log_q.values().begin(), f.log_q.values().end());
    next->fine = image;
    next->levels = {image};
    next->cells = cellBytes(replanner_->map());
    next->plan = currentPlan(*settings_);
    publish(next);
    emit("replan", Json{{"version", next->version},
                        {"cells_changed", step.cells_changed},
                        {"time_ms", step.time_ms},
                        {"valid_fraction", v.valid_fraction},
                        {"converged", step.solve.converged()}}
                       .dump());
    return {200, out.dump(), "application/json", {}};
  } catch (const InputError& e) {
    return errorResponse(400, e.what());
  } catch (const Json::exception& e) {
    return errorResponse(400, std::string("bad request: ") + e.what());
  }
}

}  // namespace hbvp::server
