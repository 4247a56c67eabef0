#pragma once
// `hbvp serve`'s HTTP layer (cpp-httplib): routes, limits and the event stream around a
// PlannerService, and the viewer page embedded in the binary (no file-system access).
#include <memory>
#include <string>
#include <thread>

#include "planner_service.hpp"

namespace httplib {
class Server;
}

namespace hbvp::server {

struct HttpOptions {
  std::string host = "127.0.0.1";  // loopback unless asked otherwise
  int port = 8080;                 // 0: any free port (port() says which)
  std::size_t max_body = 1 << 20;  // bytes; larger requests get 413
  int threads = 32;                // connections served at once (each event stream holds one)
  void validate() const;
};

/// Serves `service` until stop(). Throws hbvp::Error when the address cannot be bound.
class HttpServer {
 public:
  HttpServer(PlannerService& service, HttpOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const { return port_; }
  std::string url() const;
  /// Serves on this thread until stop() (from another thread or a signal handler's thread).
  void run();
  /// Serves on a thread of its own (tests, benchmarks); stop() joins it.
  void start();
  void stop();

 private:
  PlannerService& service_;
  HttpOptions options_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  int port_ = 0;
  int listen_socket_ = -1;
};

}  // namespace hbvp::server
