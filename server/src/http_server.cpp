#include "http_server.hpp"

#include <httplib.h>

#include <array>
#include <string_view>

#include "hbvp/error.hpp"
#include "web_assets.hpp"

namespace hbvp::server {

void HttpOptions::validate() const {
  if (port < 0 || port > 65535) {
    throw InputError("--port " + std::to_string(port) + ": must lie in [0, 65535]");
  }
  if (host.empty()) throw InputError("--host: must not be empty");
  if (threads < 2) throw InputError("serve threads: must be >= 2");
}

namespace {

void send(httplib::Response& res, const Response& r) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  res.set_content(r.body, r.content_type);
}

// The API's paths and the one method each takes; another method on them is a 405.
struct Route {
  std::string_view path;
  std::string_view method;
};
constexpr std::array<Route, 6> kRoutes = {{{"/api/map", "GET"},
                                           {"/api/field", "GET"},
                                           {"/api/occupancy", "GET"},
                                           {"/api/events", "GET"},
                                           {"/api/plan", "POST"},
                                           {"/api/edit", "POST"}}};

// Unmatched requests: 405 on a known path, 404 elsewhere, always JSON.
void unmatched(const httplib::Request& req, httplib::Response& res) {
  for (const Route& r : kRoutes) {
    if (req.path == r.path) {
      res.set_header("Allow", std::string(r.method));
      send(res, errorResponse(405, req.method + " is not allowed on " + req.path + " (use " +
                                       std::string(r.method) + ")"));
      return;
    }
  }
  if (findAsset(req.path) != nullptr) {  // the page's files: GET only
    res.set_header("Allow", "GET");
    send(res, errorResponse(405, req.method + " is not allowed on " + req.path + " (use GET)"));
    return;
  }
  send(res, errorResponse(404, "no such path: " + req.path.substr(0, 200)));
}

}  // namespace

HttpServer::HttpServer(PlannerService& service, HttpOptions options)
    : service_(service), options_(std::move(options)), http_(std::make_unique<httplib::Server>()) {
  options_.validate();
  httplib::Server& s = *http_;
  const int threads = options_.threads;
  s.new_task_queue = [threads] {
    return new httplib::ThreadPool(static_cast<std::size_t>(threads));
  };
  s.set_payload_max_length(options_.max_body);
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second `hbvp serve` on
  // a port in use would start and share its connections instead of failing.
  s.set_socket_options([this](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const char*>(&yes), sizeof(yes));
    listen_socket_ = static_cast<int>(sock);
  });
  s.set_read_timeout(10, 0);
  // A browser or script keeps its connection: httplib's default closes it after 5 requests,
  // and a client that sends on it as it closes sees a failed read.
  s.set_keep_alive_max_count(100000);
  s.set_write_timeout(10, 0);

  s.Get("/", [](const httplib::Request&, httplib::Response& res) {
    const Asset* a = findAsset("/index.html");
    res.set_content(std::string(a->body), std::string(a->content_type));
  });
  s.Get("/api/map",
        [this](const httplib::Request&, httplib::Response& res) { send(res, service_.mapInfo()); });
  s.Get("/api/occupancy", [this](const httplib::Request&, httplib::Response& res) {
    send(res, service_.occupancy());
  });
  s.Get("/api/field", [this](const httplib::Request& req, httplib::Response& res) {
    std::optional<int> level;
    if (req.has_param("level")) {
      const std::string v = req.get_param_value("level");
      if (v.empty() || v.size() > 3 || v.find_first_not_of("0123456789") != std::string::npos) {
        send(res, errorResponse(400, "level '" + v.substr(0, 20) + "': expected 0-999"));
        return;
      }
      level = std::stoi(v);
    }
    send(res, service_.field(level));
  });
  // The body is JSON whatever the Content-Type says (curl -d sends a form type).
  s.Post("/api/plan", [this](const httplib::Request& req, httplib::Response& res) {
    send(res, service_.plan(req.body));
  });
  s.Post("/api/edit", [this](const httplib::Request& req, httplib::Response& res) {
    send(res, service_.edit(req.body));
  });
  // Server-Sent Events: every event after the client's Last-Event-ID (or from now), and a
  // comment every 15 s that keeps proxies from closing the stream.
  s.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t after = 0;
    const std::string last = req.get_header_value("Last-Event-ID");
    if (!last.empty() && last.size() < 20 &&
        last.find_first_not_of("0123456789") == std::string::npos) {
      after = std::stoull(last);
    } else {
      const auto now = service_.eventsAfter(0, std::chrono::milliseconds(0));
      if (!now.empty()) after = now.back().id;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream", [this, after](std::size_t, httplib::DataSink& sink) mutable {
          const std::vector<Event> events = service_.eventsAfter(after, std::chrono::seconds(15));
          if (service_.stopped()) return false;
          std::string out;
          for (const Event& e : events) {
            out +=
                "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data + "\n\n";
            after = e.id;
          }
          if (out.empty()) out = ": keep-alive\n\n";
          return sink.write(out.data(), out.size());
        });
  });
  // The page's scripts and styles.
  s.Get("/(.+\\.(js|css|html|png))", [](const httplib::Request& req, httplib::Response& res) {
    const Asset* a = findAsset(req.path);
    if (a == nullptr) {
      send(res, errorResponse(404, "no such path: " + req.path.substr(0, 200)));
      return;
    }
    res.set_content(std::string(a->body), std::string(a->content_type));
  });
  s.Get(".*", unmatched);
  s.Post(".*", [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res); });
  s.Put(".*", [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res); });
  s.Patch(".*", [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res); });
  s.Delete(".*", [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res); });
  s.Options(".*", [](const httplib::Request& req, httplib::Response& res) { unmatched(req, res); });
  // Errors httplib answers itself (413 for a body over the limit, 400 for a malformed
  // request line) get a JSON body too.
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) {
      const std::string what = res.status == 413
                                   ? "the request body is over the limit"
                                   : "bad request (HTTP " + std::to_string(res.status) + ")";
      send(res, errorResponse(res.status, what));
    }
  });
  s.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        try {
          std::rethrow_exception(ep);
        } catch (const InputError& e) {
          send(res, errorResponse(400, e.what()));
        } catch (const std::exception& e) {
          send(res, errorResponse(500, std::string("internal error: ") + e.what()));
        }
      });

  port_ = options_.port == 0 ? s.bind_to_any_port(options_.host)
                             : (s.bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port_ <= 0) {
    throw Error("cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
                " (in use, or not an address of this machine)");
  }
  // Debian's cpp-httplib listens with a backlog of 5: 32 clients connecting at once overflowed
  // it (failed reads, and SYN retries of 1 s). Listening again on the socket raises it.
  if (listen_socket_ >= 0) ::listen(listen_socket_, SOMAXCONN);
}

HttpServer::~HttpServer() {
  stop();
}

std::string HttpServer::url() const {
  return "http://" + options_.host + ":" + std::to_string(port_) + "/";
}

void HttpServer::run() {
  http_->listen_after_bind();
}

void HttpServer::start() {
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  while (!http_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void HttpServer::stop() {
  service_.stop();
  http_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace hbvp::server
