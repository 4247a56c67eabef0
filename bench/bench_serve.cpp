// hbvp serve under load, on loopback: 32 concurrent clients x 100 mixed requests (plans from
// random starts, fields, edits that add and remove a small wall), against an in-process
// server. Reports errors and the p50 / p99 latency of each kind, side by side in one run.
//   build/test/bench/bench_serve [MAP] [--clients N] [--requests N]
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hbvp/io/map_reader.hpp"
#include "http_server.hpp"

int main(int argc, char** argv) {
  using namespace hbvp;
  std::string file = HBVP_SOURCE_DIR "/data/maps/arena2.map";
  int clients = 32, requests = 100;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--clients") && i + 1 < argc)
      clients = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--requests") && i + 1 < argc)
      requests = std::atoi(argv[++i]);
    else
      file = argv[i];
  }
  const OccupancyMap map = io::readMap(file);
  std::vector<Cell> free;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.cells(x, y) == Occupancy::Free) free.push_back({x, y});
  const Cell goal = free[free.size() / 2];
  server::PlannerService service(map, {goal}, server::ServiceOptions{.threads = 1});
  server::HttpServer http(service, server::HttpOptions{.port = 0, .threads = clients + 4});
  http.start();

  enum Kind { Plan, Field, Edit, Kinds };
  const char* names[Kinds] = {"POST /api/plan (1 start)", "GET /api/field",
                              "POST /api/edit (3x3 wall)"};
  std::vector<double> ms[Kinds];
  std::mutex m;
  std::atomic<int> errors{0};
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < clients; ++t) {
    pool.emplace_back([&, t] {
      httplib::Client c("127.0.0.1", http.port());
      c.set_read_timeout(60, 0);
      std::mt19937 rng(static_cast<unsigned>(t));
      std::vector<double> mine[Kinds];
      for (int i = 0; i < requests; ++i) {
        const int pick = static_cast<int>(rng() % 10);
        const Kind kind = pick < 5 ? Plan : pick < 8 ? Field : Edit;
        const Cell s = free[rng() % free.size()];
        const auto a = std::chrono::steady_clock::now();
        auto send = [&]() -> httplib::Result {
          if (kind == Plan) {
            return c.Post(
                "/api/plan",
                "{\"starts\": [[" + std::to_string(s.x) + "," + std::to_string(s.y) + "]]}",
                "application/json");
          }
          if (kind == Field) return c.Get("/api/field");
          const std::string rect = "[[" + std::to_string(s.x) + "," + std::to_string(s.y) + "," +
                                   std::to_string(std::min(s.x + 2, map.width() - 1)) + "," +
                                   std::to_string(std::min(s.y + 2, map.height() - 1)) + "]]";
          return c.Post("/api/edit",
                        "{\"set\": \"" + std::string(i % 2 ? "free" : "obstacle") +
                            "\", \"rects\": " + rect + "}",
                        "application/json");
        };
        const httplib::Result r = send();
        const double d =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
        // An edit that walls in the goal is refused (400): an answer, not an error.
        if (!r || (r->status != 200 && !(kind == Edit && r->status == 400))) {
          if (errors++ < 5) {
            std::fprintf(stderr, "error: %s -> %s\n", names[kind],
                         r ? (std::to_string(r->status) + " " + r->body).c_str()
                           : httplib::to_string(r.error()).c_str());
          }
        }
        mine[kind].push_back(d);
      }
      const std::lock_guard<std::mutex> lock(m);
      for (int k = 0; k < Kinds; ++k) ms[k].insert(ms[k].end(), mine[k].begin(), mine[k].end());
    });
  }
  for (std::thread& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  http.stop();
  std::printf(
      "%s: %d x %d cells, %d clients x %d requests in %.1f s, %d errors, %u hardware threads\n\n",
      file.c_str(), map.width(), map.height(), clients, requests, wall, errors.load(),
      std::thread::hardware_concurrency());
  std::printf("| request | count | p50 (ms) | p99 (ms) |\n|---|---|---|---|\n");
  for (int k = 0; k < Kinds; ++k) {
    std::vector<double>& v = ms[k];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    std::printf("| %s | %zu | %.2f | %.2f |\n", names[k], v.size(), v[v.size() / 2],
                v[std::min(v.size() - 1, v.size() * 99 / 100)]);
  }
  return errors.load() == 0 ? 0 : 1;
}
