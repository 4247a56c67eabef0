// `hbvp serve`'s HTTP layer: routes, status codes, limits, and 500 malformed requests that must
// each get a 4xx answer, after which a good request still succeeds.
#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "hbvp/io/map_reader.hpp"
#include "http_server.hpp"

namespace hbvp::server {
namespace {

using Json = nlohmann::json;

struct Running {
  PlannerService service{io::readMap(HBVP_SOURCE_DIR "/data/maps/arena2.map"), {{1, 112}}};
  HttpServer http{service, HttpOptions{.port = 0}};
  Running() { http.start(); }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", http.port());
    c.set_read_timeout(30, 0);
    return c;
  }
};

TEST(Http, RoutesAndStatusCodes) {
  Running s;
  httplib::Client c = s.client();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<canvas"), std::string::npos);
  EXPECT_EQ(c.Get("/viewer.js")->status, 200);
  EXPECT_EQ(c.Get("/viewer.css")->get_header_value("Content-Type"), "text/css; charset=utf-8");
  EXPECT_EQ(Json::parse(c.Get("/api/map")->body)["width"], 281);
  auto field = c.Get("/api/field");
  EXPECT_EQ(field->body.size(), 281u * 209u * 4u);
  EXPECT_EQ(field->get_header_value("X-Hbvp-Height"), "209");
  EXPECT_EQ(c.Get("/api/field?level=x")->status, 400);
  EXPECT_EQ(c.Get("/api/field?level=77")->status, 404);
  auto plan = c.Post("/api/plan", R"({"starts": [[268, 190]]})", "application/json");
  EXPECT_EQ(plan->status, 200);
  EXPECT_TRUE(Json::parse(plan->body)["paths"][0]["reached"]);
  auto missing = c.Get("/nothing/here");
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(Json::parse(missing->body)["error"], "no such path: /nothing/here");
  auto wrong = c.Get("/api/plan");
  EXPECT_EQ(wrong->status, 405);
  EXPECT_EQ(wrong->get_header_value("Allow"), "POST");
  EXPECT_EQ(c.Post("/api/map", "{}", "application/json")->status, 405);
  EXPECT_EQ(c.Delete("/api/edit")->status, 405);
  EXPECT_EQ(c.Post("/viewer.js", "{}", "application/json")->status, 405);
  const std::string big(1 << 21, ' ');
  auto too_big = c.Post("/api/plan", big, "application/json");
  ASSERT_TRUE(too_big);
  EXPECT_EQ(too_big->status, 413);
  EXPECT_TRUE(Json::parse(too_big->body).contains("error"));
}

TEST(Http, EventsStreamLevelsAsTheyAreReady) {
  Running s;
  std::string stream;
  std::thread listener([&] {
    httplib::Client c = s.client();
    c.Get("/api/events", [&](const char* data, std::size_t n) {
      stream.append(data, n);
      return stream.find("\"level\":0") == std::string::npos;  // stop after the finest level
    });
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  httplib::Client c = s.client();
  EXPECT_EQ(c.Post("/api/plan", R"({"goals": [[268, 190]]})", "application/json")->status, 200);
  listener.join();
  const std::size_t coarse = stream.find("\"level\":3"), fine = stream.find("\"level\":0");
  EXPECT_NE(coarse, std::string::npos) << stream;
  EXPECT_LT(coarse, fine);
  EXPECT_NE(stream.find("event: level\n"), std::string::npos);
}

// Random garbage, broken JSON, wrong types, cells outside the map, too many starts: every
// answer is a 4xx with a JSON error, the server never crashes or hangs, and afterwards a good
// request succeeds.
TEST(Http, FuzzedRequestsGet4xxAndTheServerStaysUp) {
  Running s;
  httplib::Client c = s.client();
  std::mt19937 rng(20261225);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  const std::vector<std::string> pieces = {"{",
                                           "}",
                                           "[",
                                           "]",
                                           ",",
                                           ":",
                                           "\"goals\"",
                                           "\"starts\"",
                                           "\"rects\"",
                                           "\"set\"",
                                           "\"epsilon\"",
                                           "\"direction\"",
                                           "\"method\"",
                                           "null",
                                           "true",
                                           "1e999",
                                           "-7",
                                           "3.5",
                                           "\"obstacle\"",
                                           "\"x\"",
                                           "[[1,2]]",
                                           "[[9999,1]]",
                                           "[[-1,-1]]",
                                           "[[1,112,3,4]]",
                                           "\"\\u0000\"",
                                           "\xff\xfe",
                                           "0"};
  const std::vector<std::string> paths = {
      "/api/plan",          "/api/edit",  "/api/map", "/api/field",
      "/api/../etc/passwd", "/api/plan/", "/%00",     "/api"};
  int answered = 0;
  for (int i = 0; i < 500; ++i) {
    std::string body;
    const int kind = pick(5);
    if (kind == 0) {
      for (int k = pick(40); k-- > 0;) body += static_cast<char>(rng());
    } else if (kind == 1) {
      for (int k = pick(12) + 1; k-- > 0;)
        body += pieces[static_cast<std::size_t>(pick(static_cast<int>(pieces.size())))];
    } else if (kind == 2) {
      body = R"({"starts": [)";
      for (int k = 0; k < 70; ++k) body += (k ? ",[1,1]" : "[1,1]");
      body += "]}";
    } else if (kind == 3) {
      body = R"({"set": "obstacle", "rects": [[)" + std::to_string(pick(400) - 50) + "," +
             std::to_string(pick(300) - 50) + ",1,1]]}";
    } else {
      body = R"({"goals": [[)" + std::to_string(pick(300)) + "," + std::to_string(pick(220)) +
             R"(]], "epsilon": )" + std::to_string(pick(5)) + "}";
    }
    const std::string& path = paths[static_cast<std::size_t>(pick(static_cast<int>(paths.size())))];
    httplib::Result r = pick(4) == 0 ? c.Get(path) : c.Post(path, body, "application/json");
    ASSERT_TRUE(r) << "no answer to request " << i << " (" << path << ")";
    ++answered;
    const int st = r->status;
    // A random goal may be a free cell: then the request is good, and succeeds.
    EXPECT_TRUE((st >= 400 && st < 500) || st == 200)
        << i << " " << path << " -> " << st << ": " << r->body;
    if (st != 200) {
      EXPECT_TRUE(Json::accept(r->body)) << r->body;
    }
  }
  EXPECT_EQ(answered, 500);
  auto good = c.Post("/api/plan", R"({"goals": [[1, 112]], "epsilon": 0, "starts": [[268, 190]]})",
                     "application/json");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 200) << good->body;
  EXPECT_TRUE(Json::parse(good->body)["paths"][0]["reached"]);
}

TEST(Http, SeveralClientsAtOnce) {
  Running s;
  std::vector<std::thread> clients;
  std::atomic<int> ok{0};
  for (int t = 0; t < 6; ++t) {
    clients.emplace_back([&, t] {
      httplib::Client c = s.client();
      for (int i = 0; i < 10; ++i) {
        httplib::Result r = (i + t) % 3 == 0 ? c.Get("/api/field")
                                             : c.Post("/api/plan", R"({"starts": [[268, 190]]})",
                                                      "application/json");
        ok += r && r->status == 200;
      }
    });
  }
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(ok.load(), 60);
}

TEST(Http, OptionsAreChecked) {
  PlannerService service(io::readMap(HBVP_SOURCE_DIR "/data/maps/arena2.map"), {{1, 112}});
  EXPECT_THROW(HttpServer(service, HttpOptions{.port = 70000}), InputError);
  HttpServer first(service, HttpOptions{.port = 0});
  EXPECT_THROW(HttpServer(service, HttpOptions{.port = first.port()}), Error);
}

}  // namespace
}  // namespace hbvp::server
