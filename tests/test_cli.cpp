// End-to-end tests of the hbvp executable: exit codes, error lines, JSON shape, outputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "hbvp/io/writers.hpp"
#include "hbvp/version.hpp"

namespace hbvp {
namespace {

namespace fs = std::filesystem;
using testing::runCli;

const std::string kSource = HBVP_SOURCE_DIR;
const std::string kShared = HBVP_SHARED_DIR;
const std::string kArena = kSource + "/data/maps/arena2.map";

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("hbvp-cli-test-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name, const std::string& content = "") const {
    const fs::path p = path_ / name;
    if (!content.empty()) std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
  }

 private:
  fs::path path_;
};

// One clear error line on stderr, beginning "hbvp: error:".
void expectUsageError(const testing::CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("hbvp: error:", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "missing '" << needle << "' in " << r.err;
}

// A 7x3 map: goal region on the left, a pocket on the right sealed by a wall column.
const std::string kSmallMap =
    "type octile\nheight 3\nwidth 7\nmap\n"
    "....@..\n"
    "....@..\n"
    "....@..\n";

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "info", "plan", "check", "scen", "replan", "serve", "explore"}) {
    const testing::CliResult r = runCli(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, VersionIsThePackageVersion) {
  const testing::CliResult r = runCli("--version");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "hbvp " + std::string(hbvp::version()) + "\n");
  EXPECT_EQ(std::string(hbvp::version()), std::to_string(HBVP_VERSION_MAJOR) + "." +
                                              std::to_string(HBVP_VERSION_MINOR) + "." +
                                              std::to_string(HBVP_VERSION_PATCH));
}

TEST(Cli, InfoJsonOnBundledMap) {
  const testing::CliResult r = runCli("info " + kArena + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 281);
  EXPECT_EQ(j["height"], 209);
  EXPECT_EQ(j["free_cells"].get<long>() + j["obstacle_cells"].get<long>() +
                j["unknown_cells"].get<long>() + j["goal_cells"].get<long>(),
            281L * 209L);
  EXPECT_EQ(j["free_cells"], 24311);  // passable count from shared/maps/README.md
}

TEST(Cli, InfoLoadsEverySharedMap) {
  std::vector<std::string> maps;
  for (const auto& e : fs::recursive_directory_iterator(kShared + "/maps")) {
    const std::string ext = e.path().extension().string();
    if (ext == ".map" || ext == ".yaml" || ext == ".png") maps.push_back(e.path().string());
  }
  ASSERT_GE(maps.size(), 16u);
  for (const std::string& m : maps) {
    const bool epic = m.find("/epic/") != std::string::npos;
    const testing::CliResult r =
        runCli("info " + m + (epic ? " --goal-value 255" : "") + " --json");
    ASSERT_EQ(r.code, 0) << m << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["free_cells"].get<long>() + j["obstacle_cells"].get<long>() +
                  j["unknown_cells"].get<long>() + j["goal_cells"].get<long>(),
              j["width"].get<long>() * j["height"].get<long>())
        << m;
    if (epic) {
      EXPECT_GT(j["goal_cells"].get<long>(), 0) << m;
    }
    if (m.find("/ros/") != std::string::npos) {
      EXPECT_GT(j["unknown_cells"].get<long>(), 0) << m;
    }
  }
}

TEST(Cli, BadInputsExitTwoWithOneLine) {
  TempDir tmp;
  const std::string small = tmp.file("small.map", kSmallMap);
  expectUsageError(runCli("info " + tmp.file("missing.map")), "missing.map");
  expectUsageError(runCli("info " + tmp.file("empty.map", " ")), "empty.map");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --epsilon 2"), "epsilon");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --epsilon nan"), "epsilon");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --epsilon 1 --direction 0,0"),
                   "direction");
  expectUsageError(runCli("plan " + small + " --goal 4,1"), "obstacle");
  expectUsageError(runCli("plan " + small + " --goal 9,1"), "outside");
  expectUsageError(runCli("plan " + small), "goal");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --start 4,0"), "--start 4,0 is on");
  expectUsageError(runCli("plan " + small + " --goal a,b"), "--goal");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --tolerance -1"), "tolerance");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --method bogus"), "method");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --no-such-flag"), "no-such-flag");
  // Output paths are checked before the solve.
  expectUsageError(runCli("plan " + small + " --goal 0,0 --png " + tmp.file("no/such/dir.png")),
                   "--png: directory");
  expectUsageError(runCli("plan " + small + " --goal 0,0 --field " + tmp.file("")),
                   "is a directory");
}

TEST(Cli, BadInputWritesNoFile) {
  TempDir tmp;
  const std::string small = tmp.file("small.map", kSmallMap);
  const std::size_t before = tmp.entries();
  const std::string png = tmp.file("out.png"), npy = tmp.file("out.npy");
  const testing::CliResult r =
      runCli("plan " + small + " --goal 4,1 --png " + png + " --field " + npy);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(tmp.entries(), before);
}

// A corridor is a tree: the default solves it exactly and says so, in JSON and in text.
TEST(Cli, PlanOnATreeReportsTheExactPath) {
  TempDir tmp;
  const std::string maze = tmp.file("corridor.map",
                                    "type octile\nheight 5\nwidth 7\nmap\n@@@@@@@\n@.....@\n"
                                    "@@@@@.@\n@.....@\n@@@@@@@\n");
  const testing::CliResult r = runCli("plan " + maze + " --goal 1,1 --start 1,3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solve"]["path"], "exact-tree");
  EXPECT_TRUE(j["solve"]["converged"].get<bool>());
  EXPECT_TRUE(j["paths"][0]["reached"].get<bool>()) << j["paths"][0]["reason"];
  const testing::CliResult t = runCli("plan " + maze + " --goal 1,1 --start 1,3");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("solve path: exact-tree"), std::string::npos) << t.out;
}

// The bundled arena2 with the demo's goal: the q-space FMG's last cells are relaxed one by one
// (PaperMultigridOptions::leftover_relaxation), and both outputs say so.
TEST(Cli, PlanReportsTheLastCellsRelaxedOneByOne) {
  const std::string args = "plan " + kArena + " --goal 1,112 --start 268,190";
  const testing::CliResult r = runCli(args + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solve"]["path"], "q-space");
  EXPECT_TRUE(j["solve"]["converged"].get<bool>());
  const long long local = j["solve"]["local_relaxations"].get<long long>();
  EXPECT_GT(local, 0);
  EXPECT_LE(j["solve"]["max_relative_residual"].get<double>(), 1e-6);
  const testing::CliResult t = runCli(args);
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("solve path: q-space, its last cells relaxed one by one (" +
                       std::to_string(local) + " updates)"),
            std::string::npos)
      << t.out;
}

TEST(Cli, PlanJsonAndOutputs) {
  TempDir tmp;
  const std::string png = tmp.file("f.png"), npy = tmp.file("f.npy"), csv = tmp.file("p.csv");
  const testing::CliResult r = runCli("plan " + kArena +
                                      " --goal 1,112 --start 268,190 --start 150.5,40.25 --json"
                                      " --png " +
                                      png + " --field " + npy + " --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"method", "path", "attempts", "levels", "iterations", "residual",
                          "time_ms", "converged", "threads"}) {
    EXPECT_TRUE(j["solve"].contains(key)) << key;
  }
  EXPECT_TRUE(j["solve"]["converged"].get<bool>());
  // arena2 converges in q space at the first attempt.
  EXPECT_EQ(j["solve"]["path"], "q-space");
  ASSERT_EQ(j["solve"]["attempts"].size(), 1u);
  const auto& attempt = j["solve"]["attempts"][0];
  EXPECT_EQ(attempt["path"], "q-space");
  EXPECT_TRUE(attempt["kept"].get<bool>());
  EXPECT_EQ(attempt["reason"], "converged");
  EXPECT_EQ(attempt["iterations"], j["solve"]["iterations"]);
  // time_ms is the whole solve, its setup included.
  EXPECT_GT(j["solve"]["setup_ms"].get<double>(), 0.0);
  EXPECT_LE(j["solve"]["setup_ms"].get<double>(), j["solve"]["time_ms"].get<double>());
  // arena2's free cells span almost all of it: the whole map is solved.
  EXPECT_EQ(j["solve"]["box"],
            nlohmann::json({{"x", 0}, {"y", 0}, {"width", 281}, {"height", 209}}));
  ASSERT_EQ(j["paths"].size(), 2u);
  for (const auto& p : j["paths"]) {
    EXPECT_TRUE(p["reached"].get<bool>()) << p["reason"];
    EXPECT_GT(p["length_cells"].get<double>(), 100.0);
    EXPECT_GT(p["min_clearance_cells"].get<double>(), 0.0);
    EXPECT_TRUE(p.contains("turning_rad"));
    const auto& last = p["points"].back();
    EXPECT_LE(std::hypot(last[0].get<double>() - 1.0, last[1].get<double>() - 112.0), 1.0 + 1e-9);
  }
  EXPECT_TRUE(fs::exists(png));
  EXPECT_TRUE(fs::exists(csv));
  const Grid<double> field = io::readNpy(npy);
  ASSERT_EQ(field.width(), 281);
  ASSERT_EQ(field.height(), 209);
  EXPECT_EQ(field(1, 112), 0.0);                            // goal: ln q = 0
  EXPECT_TRUE(std::isinf(field(0, 0)) && field(0, 0) < 0);  // '@' obstacle: -inf
}

TEST(Cli, UnreachableStartExitsOne) {
  TempDir tmp;
  const std::string small = tmp.file("small.map", kSmallMap);
  const testing::CliResult r = runCli("plan " + small + " --goal 0,1 --start 6,1 --json");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["paths"][0]["reached"].get<bool>());
  EXPECT_FALSE(j["paths"][0]["reason"].get<std::string>().empty());
}

TEST(Cli, StartEqualsGoal) {
  TempDir tmp;
  const testing::CliResult r =
      runCli("plan " + tmp.file("small.map", kSmallMap) + " --goal 0,1 --start 0,1 --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["paths"][0]["reached"].get<bool>());
}

TEST(Cli, CheckAndSearchMethods) {
  for (const char* method : {"hbvp", "dijkstra"}) {
    const testing::CliResult r =
        runCli("check " + kArena + " --goal 1,112 --method " + std::string(method) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["reachable_cells"].get<long>(), 20000) << method;
    EXPECT_EQ(j["valid_cells"], j["reachable_cells"]) << method;
    EXPECT_DOUBLE_EQ(j["valid_fraction"].get<double>(), 1.0) << method;
    EXPECT_TRUE(j["invalid_examples"].empty());
    EXPECT_TRUE(j.contains("solve"));
  }
  const testing::CliResult a =
      runCli("plan " + kArena + " --goal 1,112 --start 268,190 --method astar --json");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(nlohmann::json::parse(a.out)["paths"][0]["reached"].get<bool>());
}

TEST(Cli, ScenRunsRows) {
  const testing::CliResult r =
      runCli("scen " + kArena + " " + kSource + "/data/maps/arena2.map.scen --limit 30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"], 30);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 1.0);
  // Streamlines are any-angle, so they may be a little shorter than the octile optimum.
  EXPECT_GT(j["mean_length_ratio"].get<double>(), 0.9);
  EXPECT_GE(j["max_length_ratio"].get<double>(), j["mean_length_ratio"].get<double>());
  for (const char* key : {"reached", "time_ms"}) EXPECT_TRUE(j.contains(key)) << key;
  const testing::CliResult astar =
      runCli("scen " + kArena + " " + kSource + "/data/maps/arena2.map.scen --method astar --json");
  ASSERT_EQ(astar.code, 0) << astar.err;
  const auto ja = nlohmann::json::parse(astar.out);
  EXPECT_NEAR(ja["max_length_ratio"].get<double>(), 1.0, 1e-6);  // A* is optimal
}

TEST(Cli, ASolveThatDidNotConvergeIsNoPlan) {
  // SOR diverges at eps = 1 on arena2: exit 1, one line naming the method, the reason and the
  // residuals, no path reported (none is "cut off from every goal").
  for (const std::string& cmd :
       {"plan " + kArena + " --goal 273,207 --method sor --epsilon 1 --start 268,190 --json",
        "check " + kArena + " --goal 273,207 --method sor --epsilon 1",
        "plan " + kArena + " --goal 273,207 --max-iterations 1 --tolerance 1e-12"}) {
    SCOPED_TRACE(cmd);
    const testing::CliResult r = runCli(cmd);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("hbvp: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("max relative residual"), std::string::npos) << r.err;
  }
  EXPECT_NE(runCli("plan " + kArena + " --goal 273,207 --method sor --epsilon 1")
                .err.find("sor did not converge (diverging)"),
            std::string::npos);
  const testing::CliResult scen =
      runCli("scen " + kArena + " " + kSource +
             "/data/maps/arena2.map.scen --limit 3 --max-iterations 1 --tolerance 1e-12");
  EXPECT_EQ(scen.code, 1) << scen.out;
  EXPECT_NE(scen.err.find("hbvp did not converge (iteration-limit)"), std::string::npos)
      << scen.err;
}

TEST(Cli, ThreadsGiveTheSameOutput) {
  // scen runs its goals on the threads, plan its starts; every number but the times is the same.
  const std::string scen =
      "scen " + kArena + " " + kSource + "/data/maps/arena2.map.scen --limit 40 --json";
  auto strip = [](nlohmann::json j) {
    for (const char* key : {"time_ms", "solve_time_ms"}) j.erase(key);
    return j;
  };
  const testing::CliResult one = runCli(scen + " --threads 1");
  const testing::CliResult three = runCli(scen + " --threads 3");
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(three.code, 0) << three.err;
  EXPECT_EQ(strip(nlohmann::json::parse(one.out)), strip(nlohmann::json::parse(three.out)));
  const std::string plan =
      "plan " + kArena + " --goal 1,112 --start 268,190 --start 273,207 --start 110,60 --json";
  const testing::CliResult p1 = runCli(plan + " --threads 1");
  const testing::CliResult p3 = runCli(plan + " --threads 3");
  ASSERT_EQ(p1.code, 0) << p1.err;
  ASSERT_EQ(p3.code, 0) << p3.err;
  const auto j1 = nlohmann::json::parse(p1.out), j3 = nlohmann::json::parse(p3.out);
  EXPECT_EQ(j1["paths"], j3["paths"]);
  EXPECT_EQ(j1["solve"]["threads"], 1);
  EXPECT_EQ(j3["solve"]["threads"], 3);
  EXPECT_EQ(j1["solve"]["max_relative_residual"], j3["solve"]["max_relative_residual"]);
  expectUsageError(runCli(plan + " --threads -1"), "solver.threads = -1");
}

TEST(Cli, AnytimePlanStitchesLevels) {
  const testing::CliResult r =
      runCli("plan " + kArena + " --goal 130,100 --start 268,190 --anytime --speed 0.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["levels"].size(), 3u);
  double last = -1.0;
  for (const auto& l : j["levels"]) {
    EXPECT_GE(l["ready_ms"].get<double>(), last);
    last = l["ready_ms"].get<double>();
    EXPECT_TRUE(l["converged"].get<bool>());
  }
  EXPECT_EQ(j["levels"].back()["width"], 281);
  const auto& st = j["paths"][0]["stitched"];
  EXPECT_TRUE(st["reached"].get<bool>());
  EXPECT_GE(st["segments"].size(), 2u);
  EXPECT_EQ(st["segments"].back()["level"], 0);
  EXPECT_LT(st["length_ratio_to_finest"].get<double>(), 1.2);
  expectUsageError(runCli("plan " + kArena + " --goal 130,100 --anytime --method astar"),
                   "--anytime");
}

TEST(Cli, ReplanSteps) {
  TempDir tmp;
  const std::string changes = tmp.file("c.txt",
                                       "# close the passage to the right wing, then reopen it\n"
                                       "obstacle 233,100 233,110\n"
                                       "free 233,100 233,110; free 130,100; goal 60,104\n");
  const testing::CliResult r = runCli("replan " + kArena + " --goal 130,100 --changes " + changes +
                                      " --start 268,190 --verify --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["steps"].size(), 2u);
  for (const auto& s : j["steps"]) {
    EXPECT_GT(s["cells_changed"].get<long>(), 0);
    EXPECT_DOUBLE_EQ(s["valid_fraction"].get<double>(), 1.0);
    EXPECT_TRUE(s["solve"]["converged"].get<bool>());
    EXPECT_LE(s["cold"]["max_abs_diff_log_q"].get<double>(), 1e-4);
    EXPECT_TRUE(s["cold"]["same_cut_off_cells"].get<bool>());
  }
  // The first step cuts the start's room off; the second reconnects it.
  EXPECT_FALSE(j["steps"][0]["paths"][0]["reached"].get<bool>());
  EXPECT_FALSE(j["steps"][0]["paths"][0]["reason"].get<std::string>().empty());
  EXPECT_TRUE(j["steps"][1]["paths"][0]["reached"].get<bool>());
  const std::string bad = tmp.file("bad.txt", "obstacle 1,1\nwall 2,2\n");
  expectUsageError(runCli("replan " + kArena + " --goal 130,100 --changes " + bad), "bad.txt:2:");
  const std::string outside = tmp.file("out.txt", "obstacle 500,1\n");
  expectUsageError(runCli("replan " + kArena + " --goal 130,100 --changes " + outside), "outside");
}

const std::string kDataMaps = kSource + "/data/maps/";

TEST(Cli, CostsAndInflation) {
  TempDir tmp;
  // A cost layer of 252 over two_routes' upper corridor: with W = 4 the path takes the lower.
  std::string pgm = "P5\n64 40\n255\n";
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 64; ++x) pgm += (y >= 1 && y <= 5 && x >= 10 && x <= 53) ? '\xfc' : '\0';
  }
  const std::string layer = tmp.file("layer.pgm", pgm);
  const std::string map = kDataMaps + "two_routes.map";
  auto deepest = [&](const std::string& extra) {
    const testing::CliResult r =
        runCli("plan " + map + " --goal 3,3 --start 60,3 --costs " + layer + " --json " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    double y = 0;
    for (const auto& p : j["paths"][0]["points"]) y = std::max(y, p[1].get<double>());
    return y;
  };
  EXPECT_LT(deepest("--cost-weight 0"), 10.0);
  EXPECT_GT(deepest("--cost-weight 4"), 30.0);
  // The layer read as a costmap on its own: 64 x 40, all free.
  const testing::CliResult info = runCli("info " + layer + " --costmap");
  EXPECT_EQ(info.code, 0) << info.err;
  // Inflation runs where the map has no resolution, in cells.
  EXPECT_EQ(runCli("plan " + map +
                   " --goal 3,3 --start 60,3 --inflation-radius 3 "
                   "--inscribed-radius 1")
                .code,
            0);
  expectUsageError(runCli("plan " + map + " --goal 3,3 --cost-weight 11"), "cost_weight");
  expectUsageError(runCli("plan " + map + " --goal 3,3 --inflation-radius -1"), "inflation");
  expectUsageError(
      runCli("plan " + map + " --goal 3,3 --costs " + tmp.file("small.pgm", "P5\n2 2\n255\n1234")),
      "cost layer");
}

TEST(Cli, ExploreLeadsToTheFrontier) {
  TempDir tmp;
  const std::string office = kDataMaps + "office_partial.yaml";
  const std::string png = tmp.file("explore.png");
  const testing::CliResult r = runCli("explore " + office + " --start 20,50 --json --png " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["solve"]["converged"].get<bool>());
  EXPECT_TRUE(j["paths"][0]["reached"].get<bool>());
  ASSERT_TRUE(j["frontier"].is_array());
  EXPECT_GE(j["cluster_size"].get<int>(), 5);
  EXPECT_TRUE(std::filesystem::exists(png));
  const testing::CliResult text = runCli("explore " + office + " --start 20,50");
  EXPECT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("reached the frontier"), std::string::npos) << text.out;
  expectUsageError(runCli("explore " + office + " --start 20,50 --min-frontier 0"),
                   "min_cluster_size");
  expectUsageError(runCli("explore " + office + " --start 150,50"), "unknown");
  expectUsageError(runCli("explore " + office + " --start 20,50 --method astar"), "BVP");
  expectUsageError(runCli("explore " + kDataMaps + "arena2.map --start 1,112"), "no frontier");
}

}  // namespace
}  // namespace hbvp
