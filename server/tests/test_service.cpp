// The API handlers of `hbvp serve`, without a network: what each returns, and the errors.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "hbvp/error.hpp"
#include "hbvp/io/map_reader.hpp"
#include "hbvp/path.hpp"
#include "hbvp/solver.hpp"
#include "json/report_json.hpp"
#include "planner_service.hpp"

namespace hbvp::server {
namespace {

using Json = nlohmann::json;

OccupancyMap arena() {
  return io::readMap(HBVP_SOURCE_DIR "/data/maps/arena2.map");
}

Json body(const Response& r) {
  return Json::parse(r.body);
}

// An open n x n map (no goals of its own).
OccupancyMap freeMap(int n) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(n, n, Occupancy::Free);
  return m;
}

// A GS plan to a new goal on another thread, which holds the solve lock for its time limit
// on every level of the anytime pyramid.
std::future<Response> slowPlan(PlannerService& s) {
  return std::async(std::launch::async,
                    [&s] { return s.plan(R"({"method": "gs", "goals": [[3, 3]]})"); });
}

std::string header(const Response& r, const std::string& name) {
  for (const auto& [k, v] : r.headers) {
    if (k == name) return v;
  }
  return {};
}

TEST(Service, MapAndFieldDescribeTheMap) {
  PlannerService s(arena(), {{1, 112}});
  const Json m = body(s.mapInfo());
  EXPECT_EQ(m["width"], 281);
  EXPECT_EQ(m["height"], 209);
  EXPECT_EQ(m["goals"], Json::parse("[[1, 112]]"));
  EXPECT_TRUE(m["resolution"].is_null());
  const Response f = s.field(std::nullopt);
  ASSERT_EQ(f.status, 200);
  EXPECT_EQ(f.content_type, "application/octet-stream");
  ASSERT_EQ(f.body.size(), 281u * 209u * sizeof(float));
  EXPECT_EQ(header(f, "X-Hbvp-Width"), "281");
  EXPECT_EQ(header(f, "X-Hbvp-Level"), "0");
  // The layout: float32 ln q, row-major, as the library's field rounded to float.
  const Solution cold = solve(makeProblem(arena(), std::vector<Cell>{{1, 112}}));
  std::vector<float> values(281 * 209);
  std::memcpy(values.data(), f.body.data(), f.body.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double l = cold.field.log_q.values()[i];
    if (std::isinf(l)) {
      ASSERT_TRUE(std::isinf(values[i]) && values[i] < 0) << i;
    } else {
      ASSERT_NEAR(values[i], l, 1e-4 * std::max(1.0, std::abs(l))) << i;
    }
  }
  const Response occ = s.occupancy();
  ASSERT_EQ(occ.body.size(), 281u * 209u);
  EXPECT_EQ(occ.body[0], 1);              // the corner is rock
  EXPECT_EQ(occ.body[112 * 281 + 1], 0);  // the goal is free
}

TEST(Service, AnytimeLevelsAreAnnouncedCoarsestFirst) {
  PlannerService s(arena(), {{1, 112}});
  const std::uint64_t last = s.eventsAfter(0, std::chrono::milliseconds(0)).back().id;
  const Response r = s.plan(R"({"goals": [[268, 190]]})");
  ASSERT_EQ(r.status, 200) << r.body;
  const std::vector<Event> events = s.eventsAfter(last, std::chrono::milliseconds(0));
  ASSERT_GE(events.size(), 3u);
  int previous = 1000;
  for (const Event& e : events) {
    EXPECT_EQ(e.type, "level");
    const Json d = Json::parse(e.data);
    EXPECT_LT(d["level"].get<int>(), previous);
    previous = d["level"];
    const Response level = s.field(d["level"].get<int>());
    ASSERT_EQ(level.status, 200);
    EXPECT_EQ(header(level, "X-Hbvp-Width"), std::to_string(d["width"].get<int>()));
  }
  EXPECT_EQ(previous, 0);
  EXPECT_EQ(s.field(9).status, 404);
}

// A goal whose 2 x 2 block holds an obstacle: the coarse levels keep the goal's block
// (coarsenProblem), and the levels still come coarsest first.
TEST(Service, AGoalNextToAnObstacleStillHasItsLevels) {
  OccupancyMap m;
  m.cells = Grid<Occupancy>(96, 80, Occupancy::Free);
  m.cells(10, 10) = Occupancy::Obstacle;
  PlannerService s(m, {{40, 40}});
  const std::uint64_t last = s.eventsAfter(0, std::chrono::milliseconds(0)).back().id;
  const Response r = s.plan(R"({"goals": [[11, 11]], "starts": [[90, 70]]})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(body(r)["paths"][0]["reached"]);
  const std::vector<Event> events = s.eventsAfter(last, std::chrono::milliseconds(0));
  ASSERT_EQ(events.size(), 3u);
  for (std::size_t k = 0; k < events.size(); ++k) {
    EXPECT_EQ(Json::parse(events[k].data)["level"], 2 - static_cast<int>(k));
  }
}

TEST(Service, PlanGivesTheClisSolveAndPaths) {
  PlannerService s(arena(), {{1, 112}});
  const Json out = body(s.plan(R"({"starts": [[268, 190], [110, 60]], "astar": true})"));
  const Problem pb = makeProblem(arena(), std::vector<Cell>{{1, 112}});
  const Solution cold = solve(pb);
  ASSERT_EQ(out["paths"].size(), 2u);
  const StreamlineResult r = traceStreamline(pb, cold.field, {268, 190});
  const PathMetrics m = measurePath(r.points, clearanceMap(pb));
  const Json expected = json::pathJson({268, 190}, r.points, r.reached(), r.reason, m, arena());
  EXPECT_EQ(out["paths"][0], expected);
  EXPECT_EQ(out["solve"]["path"], "q-space");
  EXPECT_TRUE(out["solve"]["converged"]);
  ASSERT_EQ(out["astar"].size(), 2u);
  EXPECT_TRUE(out["astar"][0]["found"]);
  EXPECT_LT(out["astar"][0]["length_cells"].get<double>(),
            out["paths"][0]["length_cells"].get<double>() * 1.1);
  // A start on an obstacle is a path not reached, with the reason.
  const Json rock = body(s.plan(R"({"starts": [[0, 0]]})"));
  EXPECT_FALSE(rock["paths"][0]["reached"]);
  EXPECT_EQ(rock["paths"][0]["reason"], "start (0, 0) is on an obstacle");
}

TEST(Service, NewSettingsResolveAndANonConvergedFieldIsNoPlan) {
  PlannerService s(arena(), {{1, 112}});
  const Json drift =
      body(s.plan(R"({"epsilon": 1.0, "direction": [0, 1], "starts": [[268, 190]]})"));
  ASSERT_TRUE(drift["solve"]["converged"]) << drift.dump();
  ASSERT_EQ(drift["paths"].size(), 1u);
  EXPECT_TRUE(drift["paths"][0]["reached"]);
  EXPECT_EQ(drift["solve"]["method"], "hbvp");
  // GS stopped by the time limit after its first sweep: no path on its field.
  PlannerService short_lived(arena(), {{1, 112}}, ServiceOptions{.time_limit_s = 1e-6});
  const Json gs = body(short_lived.plan(R"({"method": "gs", "starts": [[268, 190]]})"));
  EXPECT_EQ(gs["solve"]["method"], "gs");
  ASSERT_FALSE(gs["solve"]["converged"]) << gs["solve"].dump();
  EXPECT_EQ(gs["solve"]["reason"], "time-limit");
  EXPECT_TRUE(gs["paths"].empty());
  EXPECT_NE(gs["warning"].get<std::string>().find("not a plan"), std::string::npos);
}

TEST(Service, EditsReplanWarmAndReportValidity) {
  PlannerService s(arena(), {{1, 112}});
  const Response r =
      s.edit(R"({"set": "obstacle", "rects": [[200, 150, 210, 160], [100, 50, 100, 50]]})");
  ASSERT_EQ(r.status, 200) << r.body;
  const Json e = body(r);
  EXPECT_EQ(e["edits"], 2);
  EXPECT_GT(e["cells_changed"].get<int>(), 0);
  EXPECT_TRUE(e["warm"]);
  EXPECT_EQ(e["valid_fraction"], 1.0);
  EXPECT_TRUE(e["solve"]["converged"]);
  EXPECT_EQ(s.occupancy().body[155 * 281 + 205], 1);
  const Json back = body(s.edit(R"({"set": "free", "rects": [[200, 150, 210, 160]]})"));
  EXPECT_EQ(back["valid_fraction"], 1.0);
}

TEST(Service, BadRequestsAre400WithTheProblemNamed) {
  PlannerService s(arena(), {{1, 112}}, ServiceOptions{.max_starts = 2, .max_rects = 2});
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "invalid JSON"},
      {"[1, 2]", "JSON object"},
      {R"({"goals": [[0, 0]]})", "on an obstacle"},
      {R"({"goals": [[999, 0]]})", "outside"},
      {R"({"goals": []})", "at least one"},
      {R"({"goals": [[1.5, 2]]})", "integer"},
      {R"({"starts": [[1, 2], [3, 4], [5, 6]]})", "at most 2"},
      {R"({"starts": [["a", 2]]})", "expected a number"},
      {R"({"starts": [[-1, 2]]})", "outside"},
      {R"({"epsilon": 2.5})", "epsilon"},
      {R"({"epsilon": "big"})", "expected a number"},
      {R"({"direction": [0, 0]})", "direction"},
      {R"({"method": "fmm"})", "method"},
      {R"({"astar": 1})", "astar"},
      {R"({"startz": []})", "unknown field 'startz'"},
  };
  for (const auto& [request, message] : cases) {
    const Response r = s.plan(request);
    EXPECT_EQ(r.status, 400) << request;
    EXPECT_NE(body(r)["error"].get<std::string>().find(message), std::string::npos)
        << request << ": " << r.body;
  }
  const std::vector<std::pair<std::string, std::string>> edits = {
      {R"({"set": "lava", "rects": [[1, 1, 2, 2]]})", "obstacle"},
      {R"({"rects": [[1, 1, 2, 2]]})", "set"},
      {R"({"set": "free"})", "rects"},
      {R"({"set": "free", "rects": [[5, 5, 1, 1]]})", "x0 <= x1"},
      {R"({"set": "free", "rects": [[0, 0, 300, 5]]})", "outside"},
      {R"({"set": "free", "rects": [[0, 0, 1]]})", "expected [x0, y0, x1, y1]"},
      {R"({"set": "free", "rects": [[0, 0, 1, 1], [0, 0, 1, 1], [0, 0, 1, 1]]})", "at most 2"},
      {R"({"set": "obstacle", "rects": [[1, 112, 1, 112]]})", "no goal"},
  };
  for (const auto& [request, message] : edits) {
    const Response r = s.edit(request);
    EXPECT_EQ(r.status, 400) << request;
    EXPECT_NE(body(r)["error"].get<std::string>().find(message), std::string::npos)
        << request << ": " << r.body;
  }
  // Nothing of it changed the map.
  EXPECT_EQ(body(s.plan(R"({"starts": [[268, 190]]})"))["paths"][0]["reached"], true);
  EXPECT_THROW(PlannerService(arena(), {{0, 0}}), InputError);
  EXPECT_THROW(PlannerService(arena(), {{1, 112}}, ServiceOptions{.max_starts = 0}), InputError);
}

// GET requests read the last field while a plan solves: a slow solve never blocks them.
TEST(Service, ReadsDoNotWaitForASolve) {
  PlannerService s(freeMap(1025), {{512, 512}}, ServiceOptions{.time_limit_s = 0.5, .threads = 1});
  auto slow = slowPlan(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.mapInfo().status, 200);
    EXPECT_EQ(s.occupancy().status, 200);
  }
  const double read_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const bool solving = slow.wait_for(std::chrono::milliseconds(0)) != std::future_status::ready;
  EXPECT_EQ(slow.get().status, 200);
  // A behaviour bound, not a speed target: the reads ran while the solve still held the lock.
  EXPECT_TRUE(solving);
  EXPECT_LT(read_ms, 1000.0);
}

// Edits that wait while another request solves are applied together, in one re-solve, and
// each of them gets that step's report.
TEST(Service, PendingEditsAreAppliedInOneStep) {
  PlannerService s(freeMap(513), {{256, 256}}, ServiceOptions{.time_limit_s = 0.3, .threads = 1});
  auto slow = slowPlan(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::vector<std::future<Response>> edits;
  for (int k = 0; k < 3; ++k) {
    edits.push_back(std::async(std::launch::async, [&s, k] {
      const std::string x = std::to_string(100 + 10 * k);
      return s.edit(R"({"set": "obstacle", "rects": [[)" + x + ",100," + x + ",110]]}");
    }));
  }
  EXPECT_EQ(slow.get().status, 200);
  std::vector<Json> answers;
  for (auto& e : edits) {
    const Response r = e.get();
    ASSERT_EQ(r.status, 200) << r.body;
    answers.push_back(body(r));
  }
  const std::string cells = s.occupancy().body;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(cells[105 * 513 + 100 + 10 * k], 1) << k;
  // Each request's report names the step it went into; together they cover 3 requests.
  int covered = 0, steps = 0;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    bool first = true;
    for (std::size_t j = 0; j < i; ++j) first = first && answers[j] != answers[i];
    if (first) covered += answers[i]["requests"].get<int>(), ++steps;
  }
  EXPECT_EQ(covered, 3);
  // The three were queued 100 ms into a GS solve of well over a second (its levels stop at
  // 0.3 s each): they cannot all have had a step of their own.
  EXPECT_LT(steps, 3);
}

}  // namespace
}  // namespace hbvp::server
